#pragma once
// Private helpers over the HDF5 C API: RAII handles and typed attribute/dataset access. Every
// failure becomes an exception naming the file and object, never HDF5's own error stack.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "multizoom/core/error.hpp"

namespace multizoom::h5 {

// Owns one HDF5 identifier and closes it with the matching H5*close.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*closer)(hid_t)) : id_(id), closer_(closer) {}
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, -1)), closer_(o.closer_) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, -1);
      closer_ = o.closer_;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Gives up ownership without closing (the caller closes and checks the result).
  void release() { id_ = -1; }
  void reset() {
    if (id_ >= 0 && closer_) closer_(id_);
    id_ = -1;
  }
  // Closes now and reports the closer's result (a dataset's close writes its buffered data: a
  // failure there is a lost write). The handle is empty afterwards either way.
  bool close() {
    const herr_t r = (id_ >= 0 && closer_) ? closer_(id_) : 0;
    id_ = -1;
    return r >= 0;
  }

 private:
  hid_t id_ = -1;
  herr_t (*closer_)(hid_t) = nullptr;
};

// Turns off HDF5's automatic error printing (once per process; idempotent).
void silence_errors();

// The cause of the last failed HDF5 call, from HDF5's error stack: the system's error text where
// the failure was a system call ("No space left on device"), else HDF5's innermost message.
std::string error_cause();

// Name of the checksum attribute every dataset written here carries (checksum() of its bytes).
inline constexpr const char* kChecksumAttribute = "Checksum_FNV1a64x4";

// 64-bit checksum of n bytes: four FNV-1a streams over the little-endian 64-bit words (word i into
// stream i mod 4), the remaining bytes into stream 0, the four results combined by FNV-1a.
std::uint64_t checksum(const void* data, std::size_t n);

// Re-opens a closed file and checks that every dataset reads back whole and matches its checksum
// attribute; throws RunError naming the file and dataset otherwise.
void verify(const std::string& path);

// Opens an existing file read-only; throws InputError for missing, non-HDF5 or damaged files.
Handle open_read(const std::string& path);
// Creates (truncates) a file for writing; throws RunError.
Handle create(const std::string& path);

bool exists(hid_t loc, const std::string& name);
bool has_attribute(hid_t loc, const std::string& name);
Handle open_group(hid_t loc, const std::string& name);
Handle create_group(hid_t loc, const std::string& name);

// Attributes. Reading converts to the requested native type; `what` names the object in errors.
std::vector<double> read_attr_doubles(hid_t loc, const std::string& name, const std::string& what);
// A scalar (one-element) numeric attribute; InputError when it is empty or has several values.
double read_attr_double(hid_t loc, const std::string& name, const std::string& what);
// Unsigned integers stored as any integer or float type, refused unless exactly convertible.
std::vector<std::uint64_t> read_attr_u64(hid_t loc, const std::string& name,
                                         const std::string& what);
std::string read_attr_string(hid_t loc, const std::string& name, const std::string& what);
void write_attr(hid_t loc, const std::string& name, double v);
void write_attr(hid_t loc, const std::string& name, std::int64_t v);
void write_attr(hid_t loc, const std::string& name, const std::vector<double>& v);
void write_attr_u64(hid_t loc, const std::string& name, const std::vector<std::uint64_t>& v);
void write_attr_i32(hid_t loc, const std::string& name, const std::vector<std::int32_t>& v);
void write_attr(hid_t loc, const std::string& name, const std::string& v);

// Shape of a dataset.
std::vector<hsize_t> dataset_shape(hid_t loc, const std::string& name, const std::string& what);
// Reads a whole dataset converted to native double / uint64 / uint8 (integers: refused unless the
// stored values convert exactly: no negative or too large values).
std::vector<double> read_doubles(hid_t loc, const std::string& name, const std::string& what);
std::vector<std::uint64_t> read_u64(hid_t loc, const std::string& name, const std::string& what);
std::vector<std::uint8_t> read_u8(hid_t loc, const std::string& name, const std::string& what);
// Writes a dataset of shape {rows} (cols == 1) or {rows, cols}.
void write_doubles(hid_t loc, const std::string& name, const double* data, hsize_t rows,
                   hsize_t cols);
void write_u64(hid_t loc, const std::string& name, const std::uint64_t* data, hsize_t rows);
void write_u8(hid_t loc, const std::string& name, const std::uint8_t* data, hsize_t rows);

// Writes a dataset of any rank, chunked (chunk dims, each >= 1) and compressed with shuffle and
// deflate at `level`. An empty dataset (a zero dimension) is written contiguous.
void write_chunked(hid_t loc, const std::string& name, hid_t mem, hid_t file_type, const void* data,
                   const std::vector<hsize_t>& dims, const std::vector<hsize_t>& chunk, int level);
// Reads a whole float dataset converted to native float.
std::vector<float> read_floats(hid_t loc, const std::string& name, const std::string& what);

// The error with its message prefixed by `file` unless it names the file already.
RunError in_file(const RunError& e, const std::string& file);

// Flushes and closes `file`, syncs it to disk, verifies it (verify) and renames tmp -> final
// atomically; throws RunError with the cause (the system's error text) on any failure.
void commit(Handle& file, const std::string& tmp, const std::string& final_path);

}  // namespace multizoom::h5
