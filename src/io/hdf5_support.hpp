#pragma once
// Checked HDF5 calls shared by the writers of src/io: a failure is an OutputError that names
// the file, the object (dataset or attribute) and HDF5's own innermost reason; identifiers close
// with their handles.
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "quicksand/errors.hpp"

namespace quicksand::io::hdf5 {

// HDF5 prints its error stack to stderr by default; the exception carries the reason instead.
// Scoped, so that other users of HDF5 in the process keep their setting.
class QuietHdf5Errors {
 public:
  QuietHdf5Errors() {
    H5Eget_auto2(H5E_DEFAULT, &function_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, function_, data_); }
  QuietHdf5Errors(const QuietHdf5Errors&) = delete;
  QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;

 private:
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

// What a failing call was working on.
struct Where {
  const std::filesystem::path& file;
  std::string_view object;  // dataset or attribute path; empty for the file itself
};

inline herr_t keep_deepest_description(unsigned, const H5E_error2_t* error, void* data) {
  if (error->desc != nullptr && error->desc[0] != '\0') *static_cast<std::string*>(data) = error->desc;
  return 0;
}

[[noreturn]] inline void fail(const Where& where, std::string_view action) {
  std::string reason;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, keep_deepest_description, &reason);
  std::string message = "HDF5 cannot " + std::string(action) + " in " + where.file.string();
  if (!where.object.empty()) message += " [" + std::string(where.object) + "]";
  if (!reason.empty()) message += ": " + reason;
  throw OutputError(message);
}

inline void check(herr_t status, const Where& where, std::string_view action) {
  if (status < 0) fail(where, action);
}

// An HDF5 identifier closed by its own close function when the handle goes.
class Handle {
 public:
  using Close = herr_t (*)(hid_t);
  Handle() = default;  // holds nothing
  Handle(hid_t id, Close closer, const Where& where, std::string_view action) : id_(id), close_(closer) {
    if (id_ < 0) fail(where, action);
  }
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)), close_(other.close_) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      release();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
      close_ = other.close_;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { release(); }

  hid_t get() const { return id_; }
  // Closing can fail (a file's last write happens here), so a file is closed through this.
  void close(const Where& where, std::string_view action) {
    const herr_t status = close_(std::exchange(id_, H5I_INVALID_HID));
    check(status, where, action);
  }

 private:
  void release() noexcept {
    if (id_ >= 0) close_(std::exchange(id_, H5I_INVALID_HID));
  }
  hid_t id_ = H5I_INVALID_HID;
  Close close_ = nullptr;
};

inline Handle scalar_space(const Where& where) {
  return {H5Screate(H5S_SCALAR), H5Sclose, where, "create a scalar dataspace"};
}

inline Handle simple_space(const std::vector<std::size_t>& shape, const Where& where) {
  const std::vector<hsize_t> dims(shape.begin(), shape.end());
  return {H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose, where,
          "create a dataspace"};
}

inline void write_attribute(hid_t object, const char* name, double value, const Where& where) {
  const Handle space = scalar_space(where);
  const Handle attribute(H5Acreate2(object, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                         H5Aclose, where, std::string("create the attribute ") + name);
  check(H5Awrite(attribute.get(), H5T_NATIVE_DOUBLE, &value), where, std::string("write the attribute ") + name);
}

inline void write_attribute(hid_t object, const char* name, std::int64_t value, const Where& where) {
  const Handle space = scalar_space(where);
  const Handle attribute(H5Acreate2(object, name, H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                         H5Aclose, where, std::string("create the attribute ") + name);
  check(H5Awrite(attribute.get(), H5T_NATIVE_INT64, &value), where, std::string("write the attribute ") + name);
}

// A fixed-length, null-terminated ASCII string: the kind h5py, h5dump and MATLAB all read.
inline void write_attribute(hid_t object, const char* name, std::string_view value, const Where& where) {
  const Handle type(H5Tcopy(H5T_C_S1), H5Tclose, where, "copy the string type");
  check(H5Tset_size(type.get(), value.size() + 1), where, "size the string type");
  check(H5Tset_strpad(type.get(), H5T_STR_NULLTERM), where, "set the string padding");
  const Handle space = scalar_space(where);
  const Handle attribute(H5Acreate2(object, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                         where, std::string("create the attribute ") + name);
  const std::string terminated(value);
  check(H5Awrite(attribute.get(), type.get(), terminated.c_str()), where,
        std::string("write the attribute ") + name);
}

inline double read_attribute_double(hid_t object, const char* name, const Where& where) {
  const Handle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose, where,
                         std::string("open the attribute ") + name);
  double value = 0.0;
  check(H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &value), where, std::string("read the attribute ") + name);
  return value;
}

inline std::int64_t read_attribute_integer(hid_t object, const char* name, const Where& where) {
  const Handle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose, where,
                         std::string("open the attribute ") + name);
  std::int64_t value = 0;
  check(H5Aread(attribute.get(), H5T_NATIVE_INT64, &value), where, std::string("read the attribute ") + name);
  return value;
}

// Fixed-length or variable-length strings, so that files touched by other tools read too.
inline std::string read_attribute_string(hid_t object, const char* name, const Where& where) {
  const std::string action = std::string("read the string attribute ") + name;
  const Handle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose, where,
                         std::string("open the attribute ") + name);
  const Handle type(H5Aget_type(attribute.get()), H5Tclose, where, action);
  if (H5Tget_class(type.get()) != H5T_STRING)
    throw std::runtime_error("attribute " + std::string(name) + " in " + where.file.string() + " [" +
                             std::string(where.object) + "] is not a string");
  const htri_t variable = H5Tis_variable_str(type.get());
  check(variable, where, action);
  if (variable > 0) {
    const Handle memory(H5Tcopy(H5T_C_S1), H5Tclose, where, action);
    check(H5Tset_size(memory.get(), H5T_VARIABLE), where, action);
    char* text = nullptr;
    check(H5Aread(attribute.get(), memory.get(), &text), where, action);
    std::string value = text != nullptr ? text : "";
    H5free_memory(text);
    return value;
  }
  const std::size_t size = H5Tget_size(type.get());
  if (size == 0) fail(where, action);
  std::string buffer(size, '\0');
  check(H5Aread(attribute.get(), type.get(), buffer.data()), where, action);
  buffer.resize(std::min(buffer.find('\0'), buffer.size()));
  return buffer;
}

inline bool has_attribute(hid_t object, const char* name, const Where& where) {
  const htri_t exists = H5Aexists(object, name);
  check(exists, where, std::string("look for the attribute ") + name);
  return exists > 0;
}

inline Handle open_file(const std::filesystem::path& path) {
  return {H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, Where{path, ""}, "open the file"};
}


// A dataset's shape, slowest axis first.
inline std::vector<std::size_t> dataset_shape(hid_t dataset, const Where& where) {
  const Handle space(H5Dget_space(dataset), H5Sclose, where, "get the dataspace");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  check(rank, where, "get the rank");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  check(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr), where, "get the dimensions");
  return {dims.begin(), dims.end()};
}

}  // namespace quicksand::io::hdf5
