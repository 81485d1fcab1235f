#pragma once
// Private helpers over the HDF5 C API: RAII handles and typed attribute/dataset access. Every
// failure becomes an exception naming the file and object, never HDF5's own error stack.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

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

 private:
  hid_t id_ = -1;
  herr_t (*closer_)(hid_t) = nullptr;
};

// Turns off HDF5's automatic error printing (once per process; idempotent).
void silence_errors();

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
std::vector<std::uint64_t> read_attr_u64(hid_t loc, const std::string& name, const std::string& what);
std::string read_attr_string(hid_t loc, const std::string& name, const std::string& what);
void write_attr(hid_t loc, const std::string& name, double v);
void write_attr(hid_t loc, const std::string& name, std::int64_t v);
void write_attr(hid_t loc, const std::string& name, const std::vector<double>& v);
void write_attr_u64(hid_t loc, const std::string& name, const std::vector<std::uint64_t>& v);
void write_attr_i32(hid_t loc, const std::string& name, const std::vector<std::int32_t>& v);
void write_attr(hid_t loc, const std::string& name, const std::string& v);

// Shape of a dataset.
std::vector<hsize_t> dataset_shape(hid_t loc, const std::string& name, const std::string& what);
// Reads a whole dataset converted to native double / uint64 / uint8.
std::vector<double> read_doubles(hid_t loc, const std::string& name, const std::string& what);
std::vector<std::uint64_t> read_u64(hid_t loc, const std::string& name, const std::string& what);
std::vector<std::uint8_t> read_u8(hid_t loc, const std::string& name, const std::string& what);
// Writes a dataset of shape {rows} (cols == 1) or {rows, cols}.
void write_doubles(hid_t loc, const std::string& name, const double* data, hsize_t rows, hsize_t cols);
void write_u64(hid_t loc, const std::string& name, const std::uint64_t* data, hsize_t rows);
void write_u8(hid_t loc, const std::string& name, const std::uint8_t* data, hsize_t rows);

// Writes a dataset of any rank, chunked (chunk dims, each >= 1) and compressed with shuffle and
// deflate at `level`. An empty dataset (a zero dimension) is written contiguous.
void write_chunked(hid_t loc, const std::string& name, hid_t mem, hid_t file_type, const void* data,
                   const std::vector<hsize_t>& dims, const std::vector<hsize_t>& chunk, int level);
// Reads a whole float dataset converted to native float.
std::vector<float> read_floats(hid_t loc, const std::string& name, const std::string& what);

// Closes `file` and renames tmp -> final atomically; throws RunError.
void commit(Handle& file, const std::string& tmp, const std::string& final_path);

}  // namespace multizoom::h5
