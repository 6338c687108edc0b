// HDF5 side of the field and particle output (layout and storage order: field_writer.hpp).
// Every HDF5 call is checked; a failure is a std::runtime_error that names the file, the object
// (dataset or attribute) and HDF5's own innermost reason.
#include "quicksand/io/field_writer.hpp"

#include "hdf5_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

#ifndef QUICKSAND_VERSION
#define QUICKSAND_VERSION "unknown"
#endif

namespace quicksand::io {
namespace {

// ---------------------------------------------------------------------------------------------
// HDF5 handles and checks

using namespace hdf5;

std::string dataset_path(std::string_view name) {
  return name.starts_with('/') ? std::string(name) : "/fields/" + std::string(name);
}

// The members of /fields: name, shape, centring.
struct FieldEntry {
  std::string name;
  std::vector<std::size_t> shape;
  std::string centring;
};

std::vector<FieldEntry> list_fields(hid_t file, const std::filesystem::path& path) {
  const Where where{path, "/fields"};
  const Handle group(H5Gopen2(file, "/fields", H5P_DEFAULT), H5Gclose, where, "open the group");
  H5G_info_t info;
  check(H5Gget_info(group.get(), &info), where, "list the group");
  std::vector<FieldEntry> fields;
  for (hsize_t index = 0; index < info.nlinks; ++index) {
    const ssize_t length =
        H5Lget_name_by_idx(group.get(), ".", H5_INDEX_NAME, H5_ITER_INC, index, nullptr, 0, H5P_DEFAULT);
    if (length < 0) fail(where, "read the name of a member");
    std::string name(static_cast<std::size_t>(length) + 1, '\0');
    if (H5Lget_name_by_idx(group.get(), ".", H5_INDEX_NAME, H5_ITER_INC, index, name.data(), name.size(),
                           H5P_DEFAULT) < 0)
      fail(where, "read the name of a member");
    name.resize(static_cast<std::size_t>(length));
    const std::string member = "/fields/" + name;
    const Where at{path, member};
    const Handle dataset(H5Dopen2(file, member.c_str(), H5P_DEFAULT), H5Dclose, at, "open the dataset");
    std::string centring =
        has_attribute(dataset.get(), "centring", at) ? read_attribute_string(dataset.get(), "centring", at) : "";
    fields.push_back({name, dataset_shape(dataset.get(), at), std::move(centring)});
  }
  return fields;
}

// ---------------------------------------------------------------------------------------------
// Names

bool is_name_character(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
         c == '.';
}

// Names become HDF5 paths, XDMF text and ParaView array names; this set is safe in all three.
void require_name(std::string_view what, std::string_view name) {
  if (name.empty() || !std::all_of(name.begin(), name.end(), is_name_character))
    throw std::invalid_argument(std::string(what) + " \"" + std::string(name) +
                                "\": a name must be non-empty and use only letters, digits, '_', '-' and '.'");
}

void require_prefix(std::string_view prefix) { require_name("output prefix", prefix); }

std::string output_file_name(const std::string& prefix, long step) {
  if (step < 0) throw std::invalid_argument("output step " + std::to_string(step) + ": a step must be >= 0");
  std::string digits = std::to_string(step);
  if (digits.size() < 6) digits.insert(0, 6 - digits.size(), '0');
  return prefix + "_" + digits + ".h5";
}

// The step of <prefix>_<digits>.h5, or -1 when the name is not one of this prefix's outputs.
long step_of_output(const std::string& prefix, const std::string& file_name) {
  const std::string head = prefix + "_";
  if (!file_name.starts_with(head) || !file_name.ends_with(".h5")) return -1;
  const std::string digits = file_name.substr(head.size(), file_name.size() - head.size() - 3);
  if (digits.empty() || digits.size() > 18 || !std::all_of(digits.begin(), digits.end(), [](char c) {
        return c >= '0' && c <= '9';
      }))
    return -1;
  const long step = std::stol(digits);
  return output_file_name(prefix, step) == file_name ? step : -1;
}

// The outputs of this prefix on disk with step <= last_step, by step.
// The outputs with this prefix up to last_step, in step order; those after it are removed (a
// killed run's outputs past the checkpoint it is restarted from: the new run writes its own).
std::vector<std::pair<long, std::filesystem::path>> earlier_outputs(const std::filesystem::path& directory,
                                                                    const std::string& prefix, long last_step) {
  std::vector<std::pair<long, std::filesystem::path>> outputs;
  std::vector<std::filesystem::path> later;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    if (!entry.is_regular_file()) continue;
    const long step = step_of_output(prefix, entry.path().filename().string());
    if (step >= 0 && step <= last_step) outputs.emplace_back(step, entry.path());
    if (step > last_step) later.push_back(entry.path());
  }
  for (const auto& path : later) {
    std::error_code error;
    if (!std::filesystem::remove(path, error) && error)
      throw std::runtime_error("cannot remove " + path.string() + ", written after the step restarted from: " + error.message());
  }
  std::sort(outputs.begin(), outputs.end());
  return outputs;
}

std::size_t product(const std::vector<std::size_t>& shape) {
  std::size_t count = 1;
  for (std::size_t extent : shape) count *= extent;
  return count;
}

std::string shape_text(const std::vector<std::size_t>& shape) {
  std::string text = "(";
  for (std::size_t axis = 0; axis < shape.size(); ++axis) {
    if (axis > 0) text += ", ";
    text += std::to_string(shape[axis]);
  }
  return text + ")";
}

void require_size(std::string_view name, std::span<const double> values, std::size_t expected,
                  std::string_view what) {
  if (values.size() != expected)
    throw std::invalid_argument("field " + std::string(name) + ": " + std::to_string(values.size()) +
                                " values given, expected " + std::to_string(expected) + " (" + std::string(what) +
                                ")");
}

const char* axis_name(Axis axis) {
  switch (axis) {
    case Axis::x: return "x";
    case Axis::y: return "y";
    case Axis::z: return "z";
  }
  return "?";
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Grid

std::size_t RectilinearGrid::cells(Axis axis) const {
  const std::vector<double>& nodes = axis == Axis::x ? x_nodes : axis == Axis::y ? y_nodes : z_nodes;
  if (axis == Axis::z && nodes.empty()) return 1;
  return nodes.empty() ? 0 : nodes.size() - 1;
}

std::size_t RectilinearGrid::cell_count() const { return cells(Axis::x) * cells(Axis::y) * cells(Axis::z); }

std::size_t RectilinearGrid::face_count(Axis normal) const { return product(face_shape(normal)); }

std::vector<std::size_t> RectilinearGrid::cell_shape() const {
  if (dimension() == 2) return {cells(Axis::y), cells(Axis::x)};
  return {cells(Axis::z), cells(Axis::y), cells(Axis::x)};
}

std::vector<std::size_t> RectilinearGrid::face_shape(Axis normal) const {
  if (normal == Axis::z && dimension() == 2) throw std::invalid_argument("a 2D grid has no z-faces");
  std::vector<std::size_t> shape = cell_shape();
  // shape runs z, y, x (2D: y, x): the normal axis is counted from the back.
  shape[shape.size() - 1 - static_cast<std::size_t>(normal)] += 1;
  return shape;
}

std::vector<std::size_t> RectilinearGrid::node_shape() const {
  if (dimension() == 2) return {y_nodes.size(), x_nodes.size()};
  return {z_nodes.size(), y_nodes.size(), x_nodes.size()};
}

void validate(const RectilinearGrid& grid) {
  auto check_axis = [](const std::vector<double>& nodes, const char* name) {
    if (nodes.size() < 2)
      throw std::invalid_argument(std::string("grid ") + name + ": " + std::to_string(nodes.size()) +
                                  " node coordinates given, at least 2 needed");
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (!std::isfinite(nodes[i]))
        throw std::invalid_argument(std::string("grid ") + name + "[" + std::to_string(i) + "] is not finite");
      if (i > 0 && !(nodes[i] > nodes[i - 1]))
        throw std::invalid_argument(std::string("grid ") + name + ": node coordinates must increase strictly, but " +
                                    name + "[" + std::to_string(i) + "] <= " + name + "[" + std::to_string(i - 1) +
                                    "]");
    }
  };
  check_axis(grid.x_nodes, "x_nodes");
  check_axis(grid.y_nodes, "y_nodes");
  if (!grid.z_nodes.empty()) check_axis(grid.z_nodes, "z_nodes");
}

std::string_view face_centring(Axis normal) {
  switch (normal) {
    case Axis::x: return "x-face";
    case Axis::y: return "y-face";
    case Axis::z: return "z-face";
  }
  return "";
}

// ---------------------------------------------------------------------------------------------
// An output being written

namespace detail {

// A file removed when this goes, while owned: from its creation to its rename.
class TemporaryFile {
 public:
  explicit TemporaryFile(std::filesystem::path path) : path_(std::move(path)) {}
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    if (!owned_) return;
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  void own() { owned_ = true; }
  void release() { owned_ = false; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  bool owned_ = false;
};

class H5Output {
 public:
  // Creates <path>.part; commit() renames it to <path>. Destroyed uncommitted (an exception, or a
  // snapshot dropped unfinished), it closes and removes the temporary file.
  explicit H5Output(std::filesystem::path path)
      : final_path_(std::move(path)),
        temporary_(std::filesystem::path(final_path_) += ".part"),
        file_(H5Fcreate(temporary_.path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
              Where{temporary_.path(), ""}, "create the file") {
    temporary_.own();  // only now: what stood at that path before (and made creating fail) is not ours
    fields_ = Handle(H5Gcreate2(file_.get(), "/fields", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                     Where{temporary_.path(), "/fields"}, "create the group");
  }

  hid_t file() const { return file_.get(); }
  const std::filesystem::path& temporary_path() const { return temporary_.path(); }

  void create_group(const char* name) {
    const Handle group(H5Gcreate2(file_.get(), name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                       Where{temporary_path(), name}, "create the group");
  }

  void write_dataset(const std::string& name, std::span<const double> values, const std::vector<std::size_t>& shape,
                     std::string_view units, std::string_view centring, std::string_view interpolated_from) {
    const Where where{temporary_path(), name};
    const Handle space = simple_space(shape, where);
    const Handle dataset(
        H5Dcreate2(file_.get(), name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
        H5Dclose, where, "create the dataset");
    // An empty dataset (no particles yet) is valid, but H5Dwrite refuses a null buffer.
    if (!values.empty())
      check(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), where,
            "write the dataset");
    write_attribute(dataset.get(), "units", units, where);
    write_attribute(dataset.get(), "centring", centring, where);
    if (!interpolated_from.empty()) write_attribute(dataset.get(), "interpolated_from", interpolated_from, where);
  }

  // 0, 1, ..., count - 1 as int64: the Polyvertex connectivity, which Xdmf3 readers need spelled out.
  void write_indices(const std::string& name, std::size_t count) {
    const Where where{temporary_path(), name};
    const Handle space = simple_space({count}, where);
    const Handle dataset(
        H5Dcreate2(file_.get(), name.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
        H5Dclose, where, "create the dataset");
    std::vector<std::int64_t> indices(count);
    for (std::size_t n = 0; n < count; ++n) indices[n] = static_cast<std::int64_t>(n);
    if (count > 0)
      check(H5Dwrite(dataset.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, indices.data()), where,
            "write the dataset");
  }

  void commit() {
    fields_.close(Where{temporary_path(), "/fields"}, "close the group");
    file_.close(Where{temporary_path(), ""}, "close the file");
    std::error_code error;
    std::filesystem::rename(temporary_path(), final_path_, error);
    if (error) throw OutputError("cannot rename " + temporary_path().string() + " to " + final_path_.filename().string() + ": " + error.message());
    temporary_.release();
  }

 private:
  // Declared in this order so that the handles close before the temporary file is removed.
  std::filesystem::path final_path_;
  TemporaryFile temporary_;
  Handle file_;
  Handle fields_;
};

OutputInProgress::OutputInProgress(std::filesystem::path path, double time, long step)
    : path_(std::move(path)), time_(time), step_(step) {
  QuietHdf5Errors quiet;
  file_ = std::make_unique<H5Output>(path_);
  const Where where{file_->temporary_path(), "/"};
  write_attribute(file_->file(), "time", time, where);
  write_attribute(file_->file(), "time_units", std::string_view("s"), where);
  write_attribute(file_->file(), "step", static_cast<std::int64_t>(step), where);
  write_attribute(file_->file(), "program", std::string_view("quicksand"), where);
  write_attribute(file_->file(), "version", std::string_view(QUICKSAND_VERSION), where);
}

OutputInProgress::OutputInProgress(OutputInProgress&&) noexcept = default;

OutputInProgress& OutputInProgress::operator=(OutputInProgress&& other) noexcept {
  if (this != &other) {
    QuietHdf5Errors quiet;
    file_.reset();
    path_ = std::move(other.path_);
    time_ = other.time_;
    step_ = other.step_;
    listed_ = std::move(other.listed_);
    names_ = std::move(other.names_);
    file_ = std::move(other.file_);
  }
  return *this;
}

OutputInProgress::~OutputInProgress() {
  QuietHdf5Errors quiet;
  file_.reset();
}

void OutputInProgress::require_open(std::string_view action) const {
  if (!file_)
    throw std::logic_error(std::string(action) + ": the output of step " + std::to_string(step_) + " (" +
                           path_.string() + ") is already finished");
}

void OutputInProgress::write_field(const std::string& name, std::string_view units, std::string_view centring,
                                   std::span<const double> values, const std::vector<std::size_t>& shape,
                                   bool listed, std::string_view interpolated_from) {
  if (std::find(names_.begin(), names_.end(), name) != names_.end())
    throw std::invalid_argument("field " + name + ": already written in this output (" + path_.string() + ")");
  const std::string dataset = "/fields/" + name;
  {
    QuietHdf5Errors quiet;
    file_->write_dataset(dataset, values, shape, units, centring, interpolated_from);
  }
  names_.push_back(name);
  if (listed) listed_.push_back({name, dataset, shape});
}

void OutputInProgress::write_array(const std::string& dataset, std::string_view units, std::string_view centring,
                                   std::span<const double> values, const std::vector<std::size_t>& shape) {
  QuietHdf5Errors quiet;
  file_->write_dataset(dataset, values, shape, units, centring, {});
}

void OutputInProgress::commit() {
  {
    QuietHdf5Errors quiet;
    file_->commit();
  }
  file_.reset();
}

}  // namespace detail

// ---------------------------------------------------------------------------------------------
// Grid fields

namespace {

void require_units(const std::string& name, std::string_view units) {
  if (units.empty())
    throw std::invalid_argument("field " + name + ": units must not be empty (\"1\" for a dimensionless field)");
}

}  // namespace

Snapshot::Snapshot(FieldWriter& writer, double time, long step)
    : OutputInProgress(writer.file_path(step), time, step), writer_(&writer) {
  const RectilinearGrid& grid = writer.grid_;
  QuietHdf5Errors quiet;
  write_attribute(file_->file(), "dimension", static_cast<std::int64_t>(grid.dimension()),
                  Where{file_->temporary_path(), "/"});
  file_->create_group("/grid");
  write_array("/grid/x_nodes", "m", "node", grid.x_nodes, {grid.x_nodes.size()});
  write_array("/grid/y_nodes", "m", "node", grid.y_nodes, {grid.y_nodes.size()});
  if (grid.dimension() == 3) write_array("/grid/z_nodes", "m", "node", grid.z_nodes, {grid.z_nodes.size()});
}

Snapshot& Snapshot::add_cell_field(const std::string& name, std::string_view units, std::span<const double> values) {
  require_open("field " + name);
  require_name("field", name);
  require_units(name, units);
  const RectilinearGrid& grid = writer_->grid_;
  require_size(name, values, grid.cell_count(), "one per cell, shape " + shape_text(grid.cell_shape()));
  write_field(name, units, "cell", values, grid.cell_shape(), true);
  return *this;
}

Snapshot& Snapshot::add_face_field(Axis normal, const std::string& name, std::string_view units,
                                   std::span<const double> values) {
  require_open("field " + name);
  require_name("field", name);
  require_units(name, units);
  const RectilinearGrid& grid = writer_->grid_;
  if (normal == Axis::z && grid.dimension() == 2)
    throw std::invalid_argument("field " + name + ": a 2D grid has no z-faces");
  const std::vector<std::size_t> shape = grid.face_shape(normal);
  require_size(name, values, product(shape),
               std::string("one per ") + axis_name(normal) + "-face, shape " + shape_text(shape));

  const std::string raw_name = name + "_" + axis_name(normal) + "face";
  if (std::find(names_.begin(), names_.end(), name) != names_.end())
    throw std::invalid_argument("field " + name + ": already written in this output (" + path().string() + ")");
  write_field(raw_name, units, face_centring(normal), values, shape, false);

  // Face (i, j, k) and the next face along the normal bound cell (i, j, k).
  const std::size_t nx = grid.cells(Axis::x), ny = grid.cells(Axis::y), nz = grid.cells(Axis::z);
  const std::size_t face_nx = nx + (normal == Axis::x ? 1 : 0);
  const std::size_t face_ny = ny + (normal == Axis::y ? 1 : 0);
  const std::size_t next = normal == Axis::x ? 1 : normal == Axis::y ? face_nx : face_nx * face_ny;
  std::vector<double>& average = writer_->face_average_;
  average.resize(grid.cell_count());
  std::size_t cell = 0;
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i, ++cell) {
        const std::size_t face = i + face_nx * (j + face_ny * k);
        average[cell] = 0.5 * (values[face] + values[face + next]);
      }
  write_field(name, units, "cell", average, grid.cell_shape(), true, raw_name);
  return *this;
}

std::filesystem::path Snapshot::finish() {
  require_open("finish");
  commit();
  const std::string file_name = path().filename().string();
  writer_->collection_.put(file_name, detail::xdmf_rect_mesh_grid(writer_->grid_, file_name, time_, step_, listed_));
  writer_->collection_.write();
  return path();
}

FieldWriter::FieldWriter(std::filesystem::path directory, std::string prefix, RectilinearGrid grid)
    : directory_(std::move(directory)),
      prefix_(std::move(prefix)),
      grid_(std::move(grid)),
      collection_(directory_ / (prefix_ + ".xmf"), prefix_) {
  require_prefix(prefix_);
  validate(grid_);
  std::filesystem::create_directories(directory_);
}

Snapshot FieldWriter::begin(double time, long step) {
  output_file_name(prefix_, step);  // checks the step before a file is created
  return Snapshot(*this, time, step);
}

std::filesystem::path FieldWriter::file_path(long step) const {
  return directory_ / output_file_name(prefix_, step);
}

std::size_t FieldWriter::keep_earlier_outputs(long last_step) {
  std::size_t kept = 0;
  for (const auto& [step, path] : earlier_outputs(directory_, prefix_, last_step)) {
    const RectilinearGrid stored = read_grid(path);
    if (stored.x_nodes != grid_.x_nodes || stored.y_nodes != grid_.y_nodes || stored.z_nodes != grid_.z_nodes)
      throw std::runtime_error(path.string() + " was written on another grid than this run's (" +
                               shape_text(stored.cell_shape()) + " cells there, " + shape_text(grid_.cell_shape()) +
                               " here, or other node coordinates); move it away or restart from a later step");
    std::vector<detail::XdmfArray> listed;
    {
      QuietHdf5Errors quiet;
      const Handle file = open_file(path);
      for (FieldEntry& field : list_fields(file.get(), path))
        if (field.centring == "cell") listed.push_back({field.name, "/fields/" + field.name, std::move(field.shape)});
    }
    const std::string file_name = path.filename().string();
    collection_.put(file_name, detail::xdmf_rect_mesh_grid(grid_, file_name, read_attribute_double(path, "time"),
                                                           step, listed));
    ++kept;
  }
  if (kept > 0) collection_.write();
  return kept;
}

// ---------------------------------------------------------------------------------------------
// Particles

ParticleSnapshot::ParticleSnapshot(ParticleWriter& writer, double time, long step, std::span<const double> positions)
    : OutputInProgress(writer.file_path(step), time, step), writer_(&writer), count_(positions.size() / 3) {
  QuietHdf5Errors quiet;
  file_->create_group("/particles");
  write_array("/particles/position", "m", "particle", positions, {count_, 3});
  file_->write_indices("/particles/vertex", count_);
}

ParticleSnapshot& ParticleSnapshot::add_scalar_field(const std::string& name, std::string_view units,
                                                     std::span<const double> values) {
  require_open("field " + name);
  require_name("field", name);
  require_units(name, units);
  require_size(name, values, count_, "one per particle, " + std::to_string(count_) + " particles");
  write_field(name, units, "particle", values, {count_}, true);
  return *this;
}

ParticleSnapshot& ParticleSnapshot::add_vector_field(const std::string& name, std::string_view units,
                                                     std::span<const double> values) {
  require_open("field " + name);
  require_name("field", name);
  require_units(name, units);
  require_size(name, values, 3 * count_, "three per particle, " + std::to_string(count_) + " particles");
  write_field(name, units, "particle", values, {count_, 3}, true);
  return *this;
}

std::filesystem::path ParticleSnapshot::finish() {
  require_open("finish");
  commit();
  const std::string file_name = path().filename().string();
  writer_->collection_.put(file_name, detail::xdmf_polyvertex_grid(count_, file_name, time_, step_, listed_));
  writer_->collection_.write();
  return path();
}

ParticleWriter::ParticleWriter(std::filesystem::path directory, std::string prefix)
    : directory_(std::move(directory)), prefix_(std::move(prefix)), collection_(directory_ / (prefix_ + ".xmf"), prefix_) {
  require_prefix(prefix_);
  std::filesystem::create_directories(directory_);
}

ParticleSnapshot ParticleWriter::begin(double time, long step, std::span<const double> positions) {
  output_file_name(prefix_, step);
  if (positions.size() % 3 != 0)
    throw std::invalid_argument("particle positions: " + std::to_string(positions.size()) +
                                " values given, expected three per particle (x, y, z)");
  return ParticleSnapshot(*this, time, step, positions);
}

std::filesystem::path ParticleWriter::file_path(long step) const {
  return directory_ / output_file_name(prefix_, step);
}

std::size_t ParticleWriter::keep_earlier_outputs(long last_step) {
  std::size_t kept = 0;
  for (const auto& [step, path] : earlier_outputs(directory_, prefix_, last_step)) {
    std::vector<detail::XdmfArray> listed;
    std::size_t count = 0;
    {
      QuietHdf5Errors quiet;
      const Handle file = open_file(path);
      const Where where{path, "/particles/position"};
      const Handle position(H5Dopen2(file.get(), "/particles/position", H5P_DEFAULT), H5Dclose, where,
                            "open the dataset");
      count = dataset_shape(position.get(), where).front();
      for (FieldEntry& field : list_fields(file.get(), path))
        listed.push_back({field.name, "/fields/" + field.name, std::move(field.shape)});
    }
    const std::string file_name = path.filename().string();
    collection_.put(file_name,
                    detail::xdmf_polyvertex_grid(count, file_name, read_attribute_double(path, "time"), step, listed));
    ++kept;
  }
  if (kept > 0) collection_.write();
  return kept;
}

// ---------------------------------------------------------------------------------------------
// Reading back

StoredField read_field(const std::filesystem::path& file, std::string_view name) {
  QuietHdf5Errors quiet;
  const std::string path = dataset_path(name);
  const Where where{file, path};
  const Handle h5 = open_file(file);
  const Handle dataset(H5Dopen2(h5.get(), path.c_str(), H5P_DEFAULT), H5Dclose, where, "open the dataset");
  StoredField field;
  field.shape = dataset_shape(dataset.get(), where);
  field.values.resize(product(field.shape));
  if (!field.values.empty())
    check(H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, field.values.data()), where,
          "read the dataset");
  if (has_attribute(dataset.get(), "units", where)) field.units = read_attribute_string(dataset.get(), "units", where);
  if (has_attribute(dataset.get(), "centring", where))
    field.centring = read_attribute_string(dataset.get(), "centring", where);
  return field;
}

RectilinearGrid read_grid(const std::filesystem::path& file) {
  RectilinearGrid grid;
  grid.x_nodes = read_field(file, "/grid/x_nodes").values;
  grid.y_nodes = read_field(file, "/grid/y_nodes").values;
  if (read_attribute_integer(file, "dimension") == 3) grid.z_nodes = read_field(file, "/grid/z_nodes").values;
  return grid;
}

double read_attribute_double(const std::filesystem::path& file, std::string_view name) {
  QuietHdf5Errors quiet;
  const Handle h5 = open_file(file);
  const std::string attribute(name);
  return read_attribute_double(h5.get(), attribute.c_str(), Where{file, "/"});
}

long read_attribute_integer(const std::filesystem::path& file, std::string_view name) {
  QuietHdf5Errors quiet;
  const Handle h5 = open_file(file);
  const std::string attribute(name);
  return static_cast<long>(read_attribute_integer(h5.get(), attribute.c_str(), Where{file, "/"}));
}

std::string read_attribute_string(const std::filesystem::path& file, std::string_view name) {
  QuietHdf5Errors quiet;
  const Handle h5 = open_file(file);
  const std::string attribute(name);
  return read_attribute_string(h5.get(), attribute.c_str(), Where{file, "/"});
}

}  // namespace quicksand::io
