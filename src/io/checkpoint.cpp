#include "quicksand/io/checkpoint.hpp"

#include <petscviewerhdf5.h>

#include <cstring>
#include <stdexcept>
#include <system_error>

#include "hdf5_support.hpp"
#include "quicksand/errors.hpp"
#include "quicksand/format.hpp"
#include "quicksand/io/run_output.hpp"

namespace quicksand::io {
namespace {

using namespace hdf5;

constexpr const char* record_group = "/run";
constexpr const char* state_group = "/state";

void write_numbers(hid_t group, const std::string& name, const std::vector<double>& values, const Where& where) {
  const Handle space = simple_space({values.size()}, where);
  const Handle dataset(H5Dcreate2(group, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                       H5Dclose, where, "create the dataset " + name);
  const double none = 0.0;
  check(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.empty() ? &none : values.data()), where,
        "write the dataset " + name);
}

// A text is one fixed-length string, in a dataset so that it has no attribute's 64 KiB limit.
void write_text(hid_t group, const std::string& name, const std::string& text, const Where& where) {
  const Handle type(H5Tcopy(H5T_C_S1), H5Tclose, where, "copy the string type");
  check(H5Tset_size(type.get(), text.size() + 1), where, "size the string type");
  check(H5Tset_strpad(type.get(), H5T_STR_NULLTERM), where, "set the string padding");
  const Handle space = scalar_space(where);
  const Handle dataset(H5Dcreate2(group, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
                       where, "create the dataset " + name);
  check(H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, text.c_str()), where, "write the dataset " + name);
}

struct GroupMembers {
  std::vector<std::string> names;
};
herr_t collect_member(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<GroupMembers*>(data)->names.emplace_back(name);
  return 0;
}

void read_record_on_rank_zero(const std::filesystem::path& path, CheckpointRecord& record) {
  QuietHdf5Errors quiet;
  const Handle file = open_file(path);
  const Where where{path, record_group};
  const Handle group(H5Gopen2(file.get(), record_group, H5P_DEFAULT), H5Gclose, where, "open the group");
  GroupMembers members;
  check(H5Literate(group.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_member, &members), where, "list the group");
  for (const std::string& name : members.names) {
    const Handle dataset(H5Dopen2(group.get(), name.c_str(), H5P_DEFAULT), H5Dclose, where, "open the dataset " + name);
    const Handle type(H5Dget_type(dataset.get()), H5Tclose, where, "get the type of " + name);
    if (H5Tget_class(type.get()) == H5T_STRING) {
      const std::size_t size = H5Tget_size(type.get());
      std::string text(size, '\0');
      const Handle memory(H5Tcopy(H5T_C_S1), H5Tclose, where, "copy the string type");
      check(H5Tset_size(memory.get(), size), where, "size the string type");
      check(H5Dread(dataset.get(), memory.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()), where, "read the dataset " + name);
      text.resize(std::strlen(text.c_str()));
      record.set_text(name, std::move(text));
    } else {
      const std::vector<std::size_t> shape = dataset_shape(dataset.get(), where);
      std::vector<double> values(shape.empty() ? 1 : shape.front());
      double none = 0.0;
      check(H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.empty() ? &none : values.data()), where,
            "read the dataset " + name);
      record.set(name, std::move(values));
    }
  }
}

// The record as bytes, to send it from rank 0: per entry a kind, the name and the payload.
void put_bytes(std::string& out, const void* data, std::size_t size) { out.append(static_cast<const char*>(data), size); }
std::string serialised(const CheckpointRecord& record) {
  std::string out;
  for (const auto& [name, values] : record.all_numbers()) {
    const std::size_t lengths[2] = {name.size(), values.size()};
    out += 'n';
    put_bytes(out, lengths, sizeof lengths);
    out += name;
    put_bytes(out, values.data(), values.size() * sizeof(double));
  }
  for (const auto& [name, text] : record.all_texts()) {
    const std::size_t lengths[2] = {name.size(), text.size()};
    out += 't';
    put_bytes(out, lengths, sizeof lengths);
    out += name;
    out += text;
  }
  return out;
}
void deserialise(const std::string& bytes, CheckpointRecord& record) {
  std::size_t at = 0;
  while (at < bytes.size()) {
    const char kind = bytes[at++];
    std::size_t lengths[2];
    std::memcpy(lengths, bytes.data() + at, sizeof lengths);
    at += sizeof lengths;
    std::string name = bytes.substr(at, lengths[0]);
    at += lengths[0];
    if (kind == 'n') {
      std::vector<double> values(lengths[1]);
      std::memcpy(values.data(), bytes.data() + at, lengths[1] * sizeof(double));
      at += lengths[1] * sizeof(double);
      record.set(name, std::move(values));
    } else {
      record.set_text(name, bytes.substr(at, lengths[1]));
      at += lengths[1];
    }
  }
}

// PETSc names a vector's dataset by the vector's object name: the checkpoint's name for the
// write, the vector's own afterwards.
class NamedForViewer {
 public:
  NamedForViewer(Vec vector, const std::string& name) : vector_(vector) {
    const char* own = nullptr;
    QS_CHECK(PetscObjectGetName(reinterpret_cast<PetscObject>(vector), &own));
    own_ = own != nullptr ? own : "";
    QS_CHECK(PetscObjectSetName(reinterpret_cast<PetscObject>(vector), name.c_str()));
  }
  ~NamedForViewer() { PetscObjectSetName(reinterpret_cast<PetscObject>(vector_), own_.c_str()); }
  NamedForViewer(const NamedForViewer&) = delete;
  NamedForViewer& operator=(const NamedForViewer&) = delete;

 private:
  Vec vector_;
  std::string own_;
};

}  // namespace

const std::vector<double>& CheckpointRecord::numbers(const std::string& name) const {
  const auto found = numbers_.find(name);
  if (found == numbers_.end())
    throw std::runtime_error(file.string() + ": the checkpoint has no " + std::string(record_group) + "/" + name +
                             " (written by another version of quicksand, or by the other engine)");
  return found->second;
}

double CheckpointRecord::number(const std::string& name) const {
  const std::vector<double>& values = numbers(name);
  if (values.size() != 1)
    throw std::runtime_error(file.string() + ": the checkpoint's " + std::string(record_group) + "/" + name + " holds " +
                             std::to_string(values.size()) + " values, not one");
  return values.front();
}

const std::string& CheckpointRecord::text(const std::string& name) const {
  const auto found = texts_.find(name);
  if (found == texts_.end())
    throw std::runtime_error(file.string() + ": the checkpoint has no " + std::string(record_group) + "/" + name +
                             " (written by another version of quicksand, or by the other engine)");
  return found->second;
}

std::filesystem::path checkpoint_path(const std::filesystem::path& output_directory) { return output_directory / "checkpoint.h5"; }

void write_checkpoint(const std::filesystem::path& path, MPI_Comm comm, const CheckpointRecord& record,
                      const std::vector<CheckpointVector>& vectors) {
  std::filesystem::path part = path;
  part += ".part";
  on_rank_zero(comm, [&] {
    QuietHdf5Errors quiet;
    Handle file(H5Fcreate(part.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, Where{part, ""}, "create the file");
    {
      const Where where{part, record_group};
      const Handle group(H5Gcreate2(file.get(), record_group, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, where,
                         "create the group");
      for (const auto& [name, values] : record.all_numbers()) write_numbers(group.get(), name, values, where);
      for (const auto& [name, text] : record.all_texts()) write_text(group.get(), name, text, where);
    }
    file.close(Where{part, ""}, "close the file");
  });
  // The vectors through PETSc's viewer, every rank its part. A file gone meanwhile (a directory
  // removed, a full disk) is an output error like the writers', HDF5's own report kept quiet.
  PetscViewer viewer = nullptr;
  QS_CHECK(PetscPushErrorHandler(PetscReturnErrorHandler, nullptr));  // PETSc's message goes into the exception alone
  QuietHdf5Errors quiet;
  try {
    QS_CHECK(PetscViewerHDF5Open(comm, part.c_str(), FILE_MODE_APPEND, &viewer));
    QS_CHECK(PetscViewerHDF5PushGroup(viewer, state_group));
    for (const CheckpointVector& v : vectors) {
      const NamedForViewer named(v.vector, v.name);
      QS_CHECK(VecView(v.vector, viewer));
    }
    QS_CHECK(PetscViewerHDF5PopGroup(viewer));
    QS_CHECK(PetscViewerDestroy(&viewer));
  } catch (const std::runtime_error& e) {
    if (viewer != nullptr) PetscViewerDestroy(&viewer);
    PetscPopErrorHandler();
    throw OutputError("cannot write the fields into " + part.string() + ": " + e.what());
  }
  QS_CHECK(PetscPopErrorHandler());
  on_rank_zero(comm, [&] {
    std::error_code error;
    std::filesystem::rename(part, path, error);
    if (error) throw OutputError("cannot rename " + part.string() + " to " + path.filename().string() + ": " + error.message());
  });
}

CheckpointRecord read_checkpoint_record(const std::filesystem::path& path, MPI_Comm comm) {
  CheckpointRecord record;
  std::string bytes;
  on_rank_zero(comm, [&] {
    read_record_on_rank_zero(path, record);
    bytes = serialised(record);
  });
  int rank = 0;
  QS_CHECK(MPI_Comm_rank(comm, &rank));
  unsigned long size = bytes.size();
  QS_CHECK(MPI_Bcast(&size, 1, MPI_UNSIGNED_LONG, 0, comm));
  bytes.resize(size);
  QS_CHECK(MPI_Bcast(bytes.data(), static_cast<int>(size), MPI_CHAR, 0, comm));
  if (rank != 0) deserialise(bytes, record);
  record.file = path;
  return record;
}

void read_checkpoint_vectors(const std::filesystem::path& path, MPI_Comm comm, const std::vector<CheckpointVector>& vectors) {
  PetscViewer viewer = nullptr;
  QS_CHECK(PetscViewerHDF5Open(comm, path.c_str(), FILE_MODE_READ, &viewer));
  QS_CHECK(PetscViewerHDF5PushGroup(viewer, state_group));
  std::string missing;
  for (const CheckpointVector& v : vectors) {
    const std::string dataset = std::string(state_group) + "/" + v.name;
    PetscBool has = PETSC_FALSE;
    QS_CHECK(PetscViewerHDF5HasDataset(viewer, dataset.c_str(), &has));
    if (!has) {
      missing = dataset;
      break;
    }
    const NamedForViewer named(v.vector, v.name);
    QS_CHECK(VecLoad(v.vector, viewer));
  }
  QS_CHECK(PetscViewerHDF5PopGroup(viewer));
  QS_CHECK(PetscViewerDestroy(&viewer));
  if (!missing.empty())
    throw std::runtime_error(path.string() + ": the checkpoint has no " + missing +
                             " (written by another version of quicksand, or by the other engine)");
}

CheckpointRecord run_checkpoint_record(const scene::Scene& scene, const std::string& engine, double time) {
  CheckpointRecord record;
  record.set_text("engine", engine);
  record.set_text("scene", scene::to_toml(scene));
  record.set("time", time);
  return record;
}

CheckpointRecord read_run_checkpoint(const scene::Scene& scene, const std::string& engine, double end, MPI_Comm comm) {
  const std::filesystem::path path = checkpoint_path(scene.output.directory);
  CheckpointRecord record;
  try {
    record = read_checkpoint_record(path, comm);
    if (record.text("engine") != engine)
      throw std::runtime_error("written by a " + record.text("engine") + " run, and this is a " + engine + " run");
  } catch (const std::runtime_error& e) {
    throw InputError({scene.file.string()}, "--restart", path.string(), std::string("cannot restart from it: ") + e.what(),
                     "the checkpoint.h5 of a " + engine + " run of this scene");
  }
  // The end may move (to continue a finished run further); every other setting must be the run's.
  const std::vector<std::string> changes = scene::changed_settings(record.text("scene"), scene::to_toml(scene), {"time.end"});
  if (!changes.empty()) {
    std::string listed;
    for (std::size_t i = 0; i < changes.size() && i < 5; ++i) listed += (i ? "; " : "") + changes[i];
    if (changes.size() > 5) listed += "; and " + std::to_string(changes.size() - 5) + " more";
    throw InputError({scene.file.string()}, "--restart", path.string(), "the checkpoint was written by a run of another scene (" + listed + ")",
                     "the scene the checkpointed run had (only time.end may change), or a new output.directory");
  }
  const double at = record.number("time");
  if (!(at < end))
    throw InputError({scene.file.string()}, "--restart", path.string(),
                     "the checkpoint is at t = " + formatted("%.9g", at) + " s, not before the end t = " + formatted("%.9g", end) + " s",
                     "a later time.end (or --end) to continue the run to");
  return record;
}

}  // namespace quicksand::io
