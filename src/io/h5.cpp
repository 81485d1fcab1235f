#include "h5.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "multizoom/core/error.hpp"
#include "multizoom/io/snapshot.hpp"

namespace multizoom::h5 {

void silence_errors() {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

}  // namespace multizoom::h5

namespace multizoom::io {
void prepare_hdf5() {
  H5dont_atexit();
}
}  // namespace multizoom::io

namespace multizoom::h5 {

namespace {

herr_t collect_error(unsigned, const H5E_error2_t* e, void* data) {
  auto* all = static_cast<std::vector<std::string>*>(data);
  if (e && e->desc) all->emplace_back(e->desc);
  return 0;
}

}  // namespace

std::string error_cause() {
  std::vector<std::string> descs;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error, &descs);
  // The sec2 driver's messages read "... errno = 28, error message = 'No space left on device',
  // ...".
  const std::string key = "error message = '";
  for (const auto& d : descs) {
    const std::size_t at = d.find(key);
    if (at == std::string::npos) continue;
    const std::size_t from = at + key.size();
    const std::size_t to = d.find('\'', from);
    return d.substr(from, to == std::string::npos ? std::string::npos : to - from);
  }
  if (!descs.empty()) return descs.back();
  return errno != 0 ? std::strerror(errno) : "unknown cause";
}

std::uint64_t checksum(const void* data, std::size_t n) {
  // Four FNV-1a streams over 64-bit words (word i into stream i mod 4: independent multiplies,
  // ~10 GB/s instead of ~1 GB/s byte by byte), the tail bytes into stream 0, then the four
  // results FNV-1a-combined.
  constexpr std::uint64_t kBasis = 1469598103934665603ull, kPrime = 1099511628211ull;
  const auto* b = static_cast<const unsigned char*>(data);
  std::uint64_t h[4] = {kBasis, kBasis, kBasis, kBasis};
  const std::size_t words = n / 8;
  std::size_t i = 0;
  for (; i + 4 <= words; i += 4)
    for (int k = 0; k < 4; ++k) {
      std::uint64_t w;
      std::memcpy(&w, b + 8 * (i + k), 8);
      h[k] = (h[k] ^ w) * kPrime;
    }
  for (; i < words; ++i) {
    std::uint64_t w;
    std::memcpy(&w, b + 8 * i, 8);
    h[i % 4] = (h[i % 4] ^ w) * kPrime;
  }
  for (std::size_t j = 8 * words; j < n; ++j) h[0] = (h[0] ^ b[j]) * kPrime;
  std::uint64_t out = kBasis;
  for (std::uint64_t x : h) out = (out ^ x) * kPrime;
  return out;
}

Handle open_read(const std::string& path) {
  silence_errors();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(fmt::format("{}: file not found", path));
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("{}: is a directory, not an HDF5 file", path));
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(fmt::format("{}: not a regular file (a FIFO, socket or device?)", path));
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw InputError(fmt::format("{}: not an HDF5 file (or its header is damaged)", path));
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0)
    throw InputError(fmt::format("{}: cannot open as HDF5 (truncated or damaged file)", path));
  return Handle(f, H5Fclose);
}

Handle create(const std::string& path) {
  silence_errors();
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw RunError(fmt::format("{}: cannot create HDF5 file", path));
  return Handle(f, H5Fclose);
}

bool exists(hid_t loc, const std::string& name) {
  return H5Lexists(loc, name.c_str(), H5P_DEFAULT) > 0 &&
         H5Oexists_by_name(loc, name.c_str(), H5P_DEFAULT) > 0;
}

bool has_attribute(hid_t loc, const std::string& name) {
  return H5Aexists(loc, name.c_str()) > 0;
}

Handle open_group(hid_t loc, const std::string& name) {
  hid_t g = H5Gopen2(loc, name.c_str(), H5P_DEFAULT);
  if (g < 0) throw InputError(fmt::format("group '{}' cannot be opened", name));
  return Handle(g, H5Gclose);
}

Handle create_group(hid_t loc, const std::string& name) {
  hid_t g = H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) throw RunError(fmt::format("cannot create group '{}'", name));
  return Handle(g, H5Gclose);
}

namespace {

template <class T>
std::vector<T> read_attr(hid_t loc, const std::string& name, const std::string& what, hid_t mem) {
  if (!has_attribute(loc, name))
    throw InputError(fmt::format("{}: attribute '{}' is missing", what, name));
  Handle a(H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!a.valid()) throw InputError(fmt::format("{}: attribute '{}' cannot be read", what, name));
  Handle space(H5Aget_space(a.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  Handle type(H5Aget_type(a.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_INTEGER && cls != H5T_FLOAT)
    throw InputError(fmt::format("{}: attribute '{}' is not numeric", what, name));
  std::vector<T> v(static_cast<std::size_t>(n < 0 ? 0 : n));
  if (!v.empty() && H5Aread(a.get(), mem, v.data()) < 0)
    throw InputError(fmt::format("{}: attribute '{}' cannot be converted", what, name));
  return v;
}

void write_attr_raw(hid_t loc, const std::string& name, hid_t mem, hid_t file_type,
                    const void* data, hsize_t n, bool scalar) {
  if (has_attribute(loc, name)) H5Adelete(loc, name.c_str());
  Handle space(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose);
  Handle a(H5Acreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), mem, data) < 0 || !a.close())
    throw RunError(fmt::format("cannot write attribute '{}': {}", name, error_cause()));
}

// Bytes of a dataset's elements as stored (every writer here stores the memory layout: native
// little-endian doubles, floats and integers).
std::size_t stored_bytes(hid_t file_type, const std::vector<hsize_t>& dims) {
  std::size_t n = H5Tget_size(file_type);
  for (hsize_t d : dims) n *= static_cast<std::size_t>(d);
  return n;
}

// Writes the checksum attribute and closes the dataset, checking both: the close writes what the
// library still buffers, and a failure there is a lost write.
void finish_dataset(Handle& d, const std::string& name, const void* data, std::size_t bytes) {
  const std::uint64_t sum = checksum(data, bytes);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a(
      H5Acreate2(d.get(), kChecksumAttribute, H5T_STD_U64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
      H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), H5T_NATIVE_UINT64, &sum) < 0 || !a.close() || !d.close())
    throw RunError(fmt::format("cannot write dataset '{}': {}", name, error_cause()));
}

Handle open_dataset(hid_t loc, const std::string& name, const std::string& what) {
  if (!exists(loc, name)) throw InputError(fmt::format("{}: dataset '{}' is missing", what, name));
  hid_t d = H5Dopen2(loc, name.c_str(), H5P_DEFAULT);
  if (d < 0) throw InputError(fmt::format("{}: dataset '{}' cannot be opened", what, name));
  return Handle(d, H5Dclose);
}

template <class T>
std::vector<T> read_dataset(hid_t loc, const std::string& name, const std::string& what, hid_t mem,
                            H5T_class_t want) {
  Handle d = open_dataset(loc, name, what);
  Handle type(H5Dget_type(d.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != want && !(want == H5T_FLOAT && cls == H5T_INTEGER))
    throw InputError(fmt::format("{}/{}: unexpected data type (expected {})", what, name,
                                 want == H5T_FLOAT ? "floating point" : "integer"));
  Handle space(H5Dget_space(d.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  std::vector<T> v(static_cast<std::size_t>(n < 0 ? 0 : n));
  if (!v.empty() && H5Dread(d.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw InputError(fmt::format("{}/{}: read failed (truncated or damaged file)", what, name));
  return v;
}

void write_dataset(hid_t loc, const std::string& name, hid_t mem, hid_t file_type, const void* data,
                   hsize_t rows, hsize_t cols) {
  hsize_t dims[2] = {rows, cols};
  Handle space(H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr), H5Sclose);
  Handle d(
      H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose);
  if (!d.valid())
    throw RunError(fmt::format("cannot create dataset '{}': {}", name, error_cause()));
  if (rows > 0 && H5Dwrite(d.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw RunError(fmt::format("cannot write dataset '{}': {}", name, error_cause()));
  finish_dataset(d, name, data, stored_bytes(file_type, {rows, cols}));
}

}  // namespace

std::vector<double> read_attr_doubles(hid_t loc, const std::string& name, const std::string& what) {
  return read_attr<double>(loc, name, what, H5T_NATIVE_DOUBLE);
}

double read_attr_double(hid_t loc, const std::string& name, const std::string& what) {
  const auto v = read_attr_doubles(loc, name, what);
  if (v.size() != 1)
    throw InputError(
        fmt::format("{}: attribute '{}' has {} values, expected one", what, name, v.size()));
  return v[0];
}

namespace {

// The class and signedness of a stored numeric type.
struct StoredKind {
  H5T_class_t cls;
  bool is_signed;
};

StoredKind stored_kind(hid_t type) {
  const H5T_class_t cls = H5Tget_class(type);
  return {cls, cls == H5T_INTEGER && H5Tget_sign(type) == H5T_SGN_2};
}

// Values stored as any integer or float type, converted to unsigned integers only where the
// conversion is exact: negative, fractional, non-finite or too large values are InputErrors (HDF5's
// own conversion clips them silently). `read(mem)` reads everything as the native type mem.
template <class Read>
std::vector<std::uint64_t> exact_unsigned(StoredKind k, std::uint64_t max, const std::string& where,
                                          Read read) {
  std::vector<std::uint64_t> out;
  if (k.cls == H5T_FLOAT) {
    const std::vector<double> v = read.template operator()<double>(H5T_NATIVE_DOUBLE);
    out.resize(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!(v[i] >= 0) || v[i] != std::floor(v[i]) || !(v[i] <= static_cast<double>(max)))
        throw InputError(fmt::format("{}: value {} at index {} is not an integer in [0, {}]", where,
                                     v[i], i, max));
      out[i] = static_cast<std::uint64_t>(v[i]);
    }
  } else if (k.is_signed) {
    const std::vector<std::int64_t> v = read.template operator()<std::int64_t>(H5T_NATIVE_INT64);
    out.resize(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i] < 0 || static_cast<std::uint64_t>(v[i]) > max)
        throw InputError(
            fmt::format("{}: value {} at index {} is outside [0, {}]", where, v[i], i, max));
      out[i] = static_cast<std::uint64_t>(v[i]);
    }
  } else {
    out = read.template operator()<std::uint64_t>(H5T_NATIVE_UINT64);
    for (std::size_t i = 0; i < out.size(); ++i)
      if (out[i] > max)
        throw InputError(
            fmt::format("{}: value {} at index {} is larger than {}", where, out[i], i, max));
  }
  return out;
}

}  // namespace

std::vector<std::uint64_t> read_attr_u64(hid_t loc, const std::string& name,
                                         const std::string& what) {
  if (!has_attribute(loc, name))
    throw InputError(fmt::format("{}: attribute '{}' is missing", what, name));
  StoredKind k{};
  {
    Handle a(H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose);
    if (!a.valid()) throw InputError(fmt::format("{}: attribute '{}' cannot be read", what, name));
    Handle type(H5Aget_type(a.get()), H5Tclose);
    k = stored_kind(type.get());
  }
  return exact_unsigned(k, UINT64_MAX, fmt::format("{}: attribute '{}'", what, name),
                        [&]<class T>(hid_t mem) { return read_attr<T>(loc, name, what, mem); });
}

std::string read_attr_string(hid_t loc, const std::string& name, const std::string& what) {
  if (!has_attribute(loc, name))
    throw InputError(fmt::format("{}: attribute '{}' is missing", what, name));
  Handle a(H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose);
  Handle type(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING)
    throw InputError(fmt::format("{}: attribute '{}' is not a string", what, name));
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    char* s = nullptr;
    if (H5Aread(a.get(), mem.get(), &s) < 0)
      throw InputError(fmt::format("{}: attribute '{}' cannot be read", what, name));
    std::string out = s ? s : "";
    H5free_memory(s);
    return out;
  }
  const std::size_t size = H5Tget_size(type.get());
  std::string out(size, '\0');
  if (H5Aread(a.get(), type.get(), out.data()) < 0)
    throw InputError(fmt::format("{}: attribute '{}' cannot be read", what, name));
  out.resize(out.find('\0') == std::string::npos ? out.size() : out.find('\0'));
  return out;
}

void write_attr(hid_t loc, const std::string& name, double v) {
  write_attr_raw(loc, name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, &v, 1, true);
}
void write_attr(hid_t loc, const std::string& name, std::int64_t v) {
  write_attr_raw(loc, name, H5T_NATIVE_INT64, H5T_STD_I64LE, &v, 1, true);
}
void write_attr(hid_t loc, const std::string& name, const std::vector<double>& v) {
  write_attr_raw(loc, name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, v.data(), v.size(), false);
}
void write_attr_u64(hid_t loc, const std::string& name, const std::vector<std::uint64_t>& v) {
  write_attr_raw(loc, name, H5T_NATIVE_UINT64, H5T_STD_U64LE, v.data(), v.size(), false);
}
void write_attr_i32(hid_t loc, const std::string& name, const std::vector<std::int32_t>& v) {
  write_attr_raw(loc, name, H5T_NATIVE_INT32, H5T_STD_I32LE, v.data(), v.size(), false);
}
void write_attr(hid_t loc, const std::string& name, const std::string& v) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), v.size() + 1);
  H5Tset_strpad(type.get(), H5T_STR_NULLTERM);
  write_attr_raw(loc, name, type.get(), type.get(), v.c_str(), 1, true);
}

std::vector<hsize_t> dataset_shape(hid_t loc, const std::string& name, const std::string& what) {
  Handle d = open_dataset(loc, name, what);
  Handle space(H5Dget_space(d.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank < 0 ? 0 : rank));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

std::vector<double> read_doubles(hid_t loc, const std::string& name, const std::string& what) {
  return read_dataset<double>(loc, name, what, H5T_NATIVE_DOUBLE, H5T_FLOAT);
}
namespace {

std::vector<std::uint64_t> read_unsigned(hid_t loc, const std::string& name,
                                         const std::string& what, std::uint64_t max) {
  StoredKind k{};
  {
    Handle d = open_dataset(loc, name, what);
    Handle type(H5Dget_type(d.get()), H5Tclose);
    k = stored_kind(type.get());
    if (k.cls != H5T_INTEGER)
      throw InputError(fmt::format("{}/{}: unexpected data type (expected integer)", what, name));
  }
  return exact_unsigned(k, max, fmt::format("{}/{}", what, name), [&]<class T>(hid_t mem) {
    return read_dataset<T>(loc, name, what, mem, H5T_INTEGER);
  });
}

}  // namespace

std::vector<std::uint64_t> read_u64(hid_t loc, const std::string& name, const std::string& what) {
  return read_unsigned(loc, name, what, UINT64_MAX);
}
std::vector<std::uint8_t> read_u8(hid_t loc, const std::string& name, const std::string& what) {
  const auto v = read_unsigned(loc, name, what, 255);
  return std::vector<std::uint8_t>(v.begin(), v.end());
}

void write_doubles(hid_t loc, const std::string& name, const double* data, hsize_t rows,
                   hsize_t cols) {
  write_dataset(loc, name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, data, rows, cols);
}
void write_u64(hid_t loc, const std::string& name, const std::uint64_t* data, hsize_t rows) {
  write_dataset(loc, name, H5T_NATIVE_UINT64, H5T_STD_U64LE, data, rows, 1);
}
void write_u8(hid_t loc, const std::string& name, const std::uint8_t* data, hsize_t rows) {
  write_dataset(loc, name, H5T_NATIVE_UINT8, H5T_STD_U8LE, data, rows, 1);
}

void write_chunked(hid_t loc, const std::string& name, hid_t mem, hid_t file_type, const void* data,
                   const std::vector<hsize_t>& dims, const std::vector<hsize_t>& chunk, int level) {
  const int rank = static_cast<int>(dims.size());
  Handle space(H5Screate_simple(rank, dims.data(), nullptr), H5Sclose);
  Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  bool empty = false;
  for (hsize_t d : dims) empty = empty || d == 0;
  if (!empty) {
    std::vector<hsize_t> c(chunk);
    for (std::size_t i = 0; i < c.size(); ++i) c[i] = std::max<hsize_t>(1, std::min(c[i], dims[i]));
    if (H5Pset_chunk(plist.get(), rank, c.data()) < 0 || H5Pset_shuffle(plist.get()) < 0 ||
        H5Pset_deflate(plist.get(), static_cast<unsigned>(level)) < 0)
      throw RunError(fmt::format("cannot set up chunked compression for dataset '{}'", name));
  }
  Handle d(
      H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, plist.get(), H5P_DEFAULT),
      H5Dclose);
  if (!d.valid())
    throw RunError(fmt::format("cannot create dataset '{}': {}", name, error_cause()));
  if (!empty && H5Dwrite(d.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw RunError(fmt::format("cannot write dataset '{}': {}", name, error_cause()));
  finish_dataset(d, name, data, stored_bytes(file_type, dims));
}

std::vector<float> read_floats(hid_t loc, const std::string& name, const std::string& what) {
  return read_dataset<float>(loc, name, what, H5T_NATIVE_FLOAT, H5T_FLOAT);
}

namespace {

struct VerifyState {
  std::string failure;  // empty while every dataset checks out
};

herr_t verify_link(hid_t root, const char* name, const H5L_info_t* info, void* data) {
  auto* st = static_cast<VerifyState*>(data);
  if (info->type != H5L_TYPE_HARD) return 0;
  Handle obj(H5Oopen(root, name, H5P_DEFAULT), H5Oclose);
  if (!obj.valid()) {
    st->failure = fmt::format("object '{}' cannot be read back", name);
    return 1;
  }
  if (H5Iget_type(obj.get()) != H5I_DATASET) return 0;
  Handle d = std::move(obj);
  if (H5Aexists(d.get(), kChecksumAttribute) <= 0) {
    st->failure = fmt::format("dataset '{}' lacks its checksum (attribute lost)", name);
    return 1;
  }
  std::uint64_t expected = 0;
  {
    Handle a(H5Aopen(d.get(), kChecksumAttribute, H5P_DEFAULT), H5Aclose);
    if (!a.valid() || H5Aread(a.get(), H5T_NATIVE_UINT64, &expected) < 0) {
      st->failure = fmt::format("dataset '{}': checksum cannot be read", name);
      return 1;
    }
  }
  Handle type(H5Dget_type(d.get()), H5Tclose);
  Handle space(H5Dget_space(d.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  std::vector<unsigned char> buf(static_cast<std::size_t>(n < 0 ? 0 : n) * H5Tget_size(type.get()));
  if (!buf.empty() && H5Dread(d.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0) {
    st->failure = fmt::format("dataset '{}' does not read back: {}", name, error_cause());
    return 1;
  }
  if (checksum(buf.data(), buf.size()) != expected) {
    st->failure = fmt::format("dataset '{}' reads back different data (checksum mismatch)", name);
    return 1;
  }
  return 0;
}

}  // namespace

void verify(const std::string& path) {
  silence_errors();
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0)
    throw RunError(fmt::format("{}: written file does not open again: {}", path, error_cause()));
  Handle file(f, H5Fclose);
  VerifyState st;
  const herr_t r = H5Lvisit(file.get(), H5_INDEX_NAME, H5_ITER_NATIVE, verify_link, &st);
  if (!st.failure.empty())
    throw RunError(fmt::format("{}: verification failed: {}", path, st.failure));
  if (r < 0) throw RunError(fmt::format("{}: verification failed: {}", path, error_cause()));
}

RunError in_file(const RunError& e, const std::string& file) {
  const std::string w = e.what();
  return w.starts_with(file) ? e : RunError(file + ": " + w);
}

void commit(Handle& file, const std::string& tmp, const std::string& final_path) {
  if (H5Fflush(file.get(), H5F_SCOPE_GLOBAL) < 0)
    throw RunError(fmt::format("{}: write failed: {}", tmp, error_cause()));
  if (!file.close())
    throw RunError(fmt::format("{}: closing the file failed: {}", tmp, error_cause()));
  // The data must be on disk before the name says the file is complete.
  const int fd = ::open(tmp.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    const std::string cause = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    throw RunError(fmt::format("{}: fsync failed: {}", tmp, cause));
  }
  ::close(fd);
  verify(tmp);
  std::error_code ec;
  std::filesystem::rename(tmp, final_path, ec);
  if (ec) throw RunError(fmt::format("{}: cannot rename to {}: {}", tmp, final_path, ec.message()));
  // The rename itself is durable once the folder is synced.
  const auto dir = std::filesystem::path(final_path).parent_path();
  const int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace multizoom::h5
