#include "h5.hpp"

#include <fmt/format.h>

#include <algorithm>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <fcntl.h>
#include <unistd.h>

#include "multizoom/core/error.hpp"

namespace multizoom::h5 {

void silence_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

Handle open_read(const std::string& path) {
  silence_errors();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(fmt::format("{}: file not found", path));
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("{}: is a directory, not an HDF5 file", path));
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

void write_attr_raw(hid_t loc, const std::string& name, hid_t mem, hid_t file_type, const void* data,
                    hsize_t n, bool scalar) {
  if (has_attribute(loc, name)) H5Adelete(loc, name.c_str());
  Handle space(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose);
  Handle a(H5Acreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), mem, data) < 0)
    throw RunError(fmt::format("cannot write attribute '{}'", name));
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
  Handle d(H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                      H5P_DEFAULT),
           H5Dclose);
  if (!d.valid()) throw RunError(fmt::format("cannot create dataset '{}'", name));
  if (rows > 0 && H5Dwrite(d.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw RunError(fmt::format("cannot write dataset '{}'", name));
}

}  // namespace

std::vector<double> read_attr_doubles(hid_t loc, const std::string& name, const std::string& what) {
  return read_attr<double>(loc, name, what, H5T_NATIVE_DOUBLE);
}
std::vector<std::uint64_t> read_attr_u64(hid_t loc, const std::string& name, const std::string& what) {
  return read_attr<std::uint64_t>(loc, name, what, H5T_NATIVE_UINT64);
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
std::vector<std::uint64_t> read_u64(hid_t loc, const std::string& name, const std::string& what) {
  return read_dataset<std::uint64_t>(loc, name, what, H5T_NATIVE_UINT64, H5T_INTEGER);
}
std::vector<std::uint8_t> read_u8(hid_t loc, const std::string& name, const std::string& what) {
  return read_dataset<std::uint8_t>(loc, name, what, H5T_NATIVE_UINT8, H5T_INTEGER);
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
  Handle d(H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, plist.get(),
                      H5P_DEFAULT),
           H5Dclose);
  if (!d.valid()) throw RunError(fmt::format("cannot create dataset '{}'", name));
  if (!empty && H5Dwrite(d.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw RunError(fmt::format("cannot write dataset '{}'", name));
}

std::vector<float> read_floats(hid_t loc, const std::string& name, const std::string& what) {
  return read_dataset<float>(loc, name, what, H5T_NATIVE_FLOAT, H5T_FLOAT);
}

void commit(Handle& file, const std::string& tmp, const std::string& final_path) {
  if (H5Fflush(file.get(), H5F_SCOPE_GLOBAL) < 0) throw RunError(fmt::format("{}: flush failed", tmp));
  const hid_t id = file.get();
  file.release();
  if (H5Fclose(id) < 0) throw RunError(fmt::format("{}: closing the file failed", tmp));
  // The data must be on disk before the name says the file is complete.
  const int fd = ::open(tmp.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    if (fd >= 0) ::close(fd);
    throw RunError(fmt::format("{}: fsync failed", tmp));
  }
  ::close(fd);
  std::error_code ec;
  std::filesystem::rename(tmp, final_path, ec);
  if (ec)
    throw RunError(fmt::format("{}: cannot rename to {}: {}", tmp, final_path, ec.message()));
}

}  // namespace multizoom::h5
