#pragma once
// Field and particle output: one HDF5 file per output time, and beside them one XDMF file that
// lists every output written so far, so that ParaView opens the whole series at once.
//
// A grid output <directory>/<prefix>_<step>.h5 (step zero-padded to 6 digits) holds
//   file attributes  time (double, s), time_units = "s", step (int64), program = "quicksand",
//                    version, dimension (2 or 3)
//   /grid/x_nodes, /grid/y_nodes, /grid/z_nodes (3D only)   node coordinates, units = "m"
//   /fields/<name>   one dataset per field, with attributes units and centring
//                    ("cell", "x-face", "y-face", "z-face"; "particle" in particle outputs)
//
// Storage order: x varies fastest, then y, then z. With nx, ny, nz cells per axis,
//   cell (i, j, k)    is value  i + nx * (j + ny * k)         dataset shape (nz, ny, nx)
//   x-face (i, j, k)  is value  i + (nx + 1) * (j + ny * k)   dataset shape (nz, ny, nx + 1)
//   y-face (i, j, k)  is value  i + nx * (j + (ny + 1) * k)   dataset shape (nz, ny + 1, nx)
//   z-face (i, j, k)  is value  i + nx * (j + ny * k)         dataset shape (nz + 1, ny, nx)
// and in 2D the same without k and nz: cells (ny, nx), x-faces (ny, nx + 1), y-faces (ny + 1, nx).
// x-face i lies at x = x_nodes[i], between cells i - 1 and i. Dataset shapes are written slowest
// axis first, which is also the order of XDMF's Dimensions, so the XDMF repeats them unchanged.
//
// A face field `u_f` on x-faces is stored raw as /fields/u_f_xface (for restart and analysis) and,
// averaged to cell centres, as the cell field /fields/u_f (attribute interpolated_from =
// "u_f_xface"): the XDMF lists cell fields only, so ParaView shows `u_f` on the cells. The cell
// centre lies midway between its two faces, so the average of the two is the linear interpolant
// also on a graded grid.
//
// The .h5 is written under a temporary name (<name>.part) and renamed when complete; the .xmf is
// rewritten whole and renamed over the old one after each output. A run killed at any moment
// leaves every output it finished listed in a readable .xmf (this survives the death of the
// process, not the loss of the machine's unflushed disk cache).
//
// The writers are serial: one process writes each file.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace quicksand::io {

enum class Axis { x = 0, y = 1, z = 2 };

// A Cartesian grid given by its node coordinates per axis (m), strictly increasing, at least two
// nodes per axis; the spacing may vary (graded grid). 2D when z_nodes is empty.
struct RectilinearGrid {
  std::vector<double> x_nodes;
  std::vector<double> y_nodes;
  std::vector<double> z_nodes;

  int dimension() const { return z_nodes.empty() ? 2 : 3; }
  std::size_t cells(Axis axis) const;  // nodes - 1 along the axis; 1 for z in 2D
  std::size_t cell_count() const;
  std::size_t face_count(Axis normal) const;
  // Dataset shapes, slowest axis first (see the storage order above).
  std::vector<std::size_t> cell_shape() const;
  std::vector<std::size_t> face_shape(Axis normal) const;
  std::vector<std::size_t> node_shape() const;  // XDMF's topology Dimensions
};

// Throws std::invalid_argument unless every axis has at least two finite, strictly increasing
// node coordinates (z: none, or at least two).
void validate(const RectilinearGrid& grid);

// "x-face", "y-face", "z-face".
std::string_view face_centring(Axis normal);

namespace detail {

class H5Output;  // the .h5 being written, in field_writer.cpp

// One array an XDMF grid lists: its name in ParaView, its dataset in the .h5 and its shape.
struct XdmfArray {
  std::string name;
  std::string dataset;
  std::vector<std::size_t> shape;
};

// The <Grid> element of one output.
std::string xdmf_rect_mesh_grid(const RectilinearGrid& grid, const std::string& file_name, double time,
                                long step, const std::vector<XdmfArray>& cell_fields);
// Particle fields of shape (N) are scalars, of shape (N, 3) vectors.
std::string xdmf_polyvertex_grid(std::size_t particle_count, const std::string& file_name, double time,
                                 long step, const std::vector<XdmfArray>& fields);

// An .xmf file holding a temporal collection of grids, rewritten whole (temporary file, then
// rename) by write(). One grid per .h5 file: putting a file again replaces its grid.
class TemporalCollection {
 public:
  TemporalCollection(std::filesystem::path xmf_path, std::string name);
  void put(const std::string& file_name, std::string grid_xml);
  void write() const;
  std::size_t size() const { return grids_.size(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  struct Entry {
    std::string file_name;
    std::string grid_xml;
  };
  std::filesystem::path path_;
  std::string name_;
  std::vector<Entry> grids_;
};

// What a grid snapshot and a particle snapshot share: an .h5 under its temporary name until
// commit(), and the fields the XDMF will list.
class OutputInProgress {
 public:
  OutputInProgress(OutputInProgress&&) noexcept;
  OutputInProgress& operator=(OutputInProgress&&) noexcept;
  ~OutputInProgress();  // an output never finished is discarded: its temporary file is removed
  OutputInProgress(const OutputInProgress&) = delete;
  OutputInProgress& operator=(const OutputInProgress&) = delete;

 protected:
  OutputInProgress(std::filesystem::path path, double time, long step);
  // Writes /fields/<name>; listed fields appear in the XDMF.
  void write_field(const std::string& name, std::string_view units, std::string_view centring,
                   std::span<const double> values, const std::vector<std::size_t>& shape, bool listed,
                   std::string_view interpolated_from = {});
  void write_array(const std::string& dataset, std::string_view units, std::string_view centring,
                   std::span<const double> values, const std::vector<std::size_t>& shape);
  // Closes the file and gives it its final name.
  void commit();
  void require_open(std::string_view action) const;
  const std::filesystem::path& path() const { return path_; }

  std::filesystem::path path_;
  double time_;
  long step_;
  std::vector<XdmfArray> listed_;
  std::vector<std::string> names_;
  std::unique_ptr<H5Output> file_;
};

}  // namespace detail

class FieldWriter;

// One output time of a FieldWriter, from begin() to finish(). Each add_* writes its field at
// once (nothing is copied). Discarded unfinished, it leaves no file behind. The writer must
// outlive its snapshots.
class Snapshot : private detail::OutputInProgress {
 public:
  // `values` has grid.cell_count() entries in the storage order of the file comment.
  Snapshot& add_cell_field(const std::string& name, std::string_view units, std::span<const double> values);
  // `values` has grid.face_count(normal) entries. Stored as <name>_xface (yface, zface), and
  // averaged to the cells as the cell field <name>.
  Snapshot& add_face_field(Axis normal, const std::string& name, std::string_view units,
                           std::span<const double> values);
  // Writes the .h5 under its final name and rewrites the .xmf; returns the .h5 path.
  std::filesystem::path finish();

 private:
  friend class FieldWriter;
  Snapshot(FieldWriter& writer, double time, long step);
  FieldWriter* writer_;
};

// Grid fields, one .h5 per output time and one <prefix>.xmf listing them all.
//
//   FieldWriter writer("out", "bed", grid);
//   writer.begin(time, step).add_cell_field("eps_f", "1", eps_f)
//                           .add_face_field(Axis::x, "u_f", "m/s", u_f).finish();
class FieldWriter {
 public:
  // Creates `directory` if needed. `prefix`: letters, digits, '_', '-', '.'.
  FieldWriter(std::filesystem::path directory, std::string prefix, RectilinearGrid grid);
  // One writer per .xmf: a copy would rewrite the same file with a different list. A writer may
  // move, but not while one of its snapshots is open.
  FieldWriter(const FieldWriter&) = delete;
  FieldWriter& operator=(const FieldWriter&) = delete;
  FieldWriter(FieldWriter&&) noexcept = default;
  FieldWriter& operator=(FieldWriter&&) noexcept = default;

  // time in s; step >= 0 names the file. Writing a step again replaces its file and its entry.
  [[nodiscard]] Snapshot begin(double time, long step);

  // Lists the outputs of an earlier run with this prefix and step <= last_step that are on disk,
  // so that a run restarted from last_step keeps them in its .xmf, and removes those after it.
  // Returns how many it kept; rewrites the .xmf. Throws std::runtime_error when one of them was
  // written on another grid.
  std::size_t keep_earlier_outputs(long last_step);

  const RectilinearGrid& grid() const { return grid_; }
  std::filesystem::path file_path(long step) const;
  const std::filesystem::path& xdmf_path() const { return collection_.path(); }
  std::size_t output_count() const { return collection_.size(); }

 private:
  friend class Snapshot;
  std::filesystem::path directory_;
  std::string prefix_;
  RectilinearGrid grid_;
  detail::TemporalCollection collection_;
  std::vector<double> face_average_;  // face fields averaged to the cells, reused across outputs
};

class ParticleWriter;

// One output time of a ParticleWriter.
class ParticleSnapshot : private detail::OutputInProgress {
 public:
  // One value per particle.
  ParticleSnapshot& add_scalar_field(const std::string& name, std::string_view units,
                                     std::span<const double> values);
  // Three values per particle, (x, y, z) of particle 0 first: shape (N, 3).
  ParticleSnapshot& add_vector_field(const std::string& name, std::string_view units,
                                     std::span<const double> values);
  std::filesystem::path finish();

 private:
  friend class ParticleWriter;
  ParticleSnapshot(ParticleWriter& writer, double time, long step, std::span<const double> positions);
  ParticleWriter* writer_;
  std::size_t count_;
};

// Particles, one .h5 per output time and one <prefix>.xmf, a temporal collection of Polyvertex
// grids. The .h5 holds the file attributes of a grid output (less dimension),
//   /particles/position   shape (N, 3), (x, y, z) of particle 0 first, units = "m"
//   /particles/vertex     0 .. N-1 (int64), the Polyvertex connectivity
//   /fields/<name>        shape (N) or (N, 3), centring = "particle"
class ParticleWriter {
 public:
  ParticleWriter(std::filesystem::path directory, std::string prefix);
  ParticleWriter(const ParticleWriter&) = delete;
  ParticleWriter& operator=(const ParticleWriter&) = delete;
  ParticleWriter(ParticleWriter&&) noexcept = default;
  ParticleWriter& operator=(ParticleWriter&&) noexcept = default;

  // `positions`: 3 N values, (x, y, z) of particle 0 first. N = 0 (no particles yet) is a valid
  // output; ParaView's Xdmf3 readers show it empty, its legacy XDMF Reader also reports an error
  // for that time (it cannot read empty arrays) and goes on with the others.
  [[nodiscard]] ParticleSnapshot begin(double time, long step, std::span<const double> positions);
  // As FieldWriter::keep_earlier_outputs.
  std::size_t keep_earlier_outputs(long last_step);

  std::filesystem::path file_path(long step) const;
  const std::filesystem::path& xdmf_path() const { return collection_.path(); }
  std::size_t output_count() const { return collection_.size(); }

 private:
  friend class ParticleSnapshot;
  std::filesystem::path directory_;
  std::string prefix_;
  detail::TemporalCollection collection_;
};

// Reading back, for tests and restart. `name` is a field under /fields, or an absolute dataset
// path ("/grid/x_nodes", "/particles/position").
struct StoredField {
  std::vector<double> values;
  std::vector<std::size_t> shape;  // slowest axis first, as stored
  std::string units;
  std::string centring;
};
StoredField read_field(const std::filesystem::path& file, std::string_view name);
RectilinearGrid read_grid(const std::filesystem::path& file);
// Attributes of the file itself (time, step, program, ...).
double read_attribute_double(const std::filesystem::path& file, std::string_view name);
long read_attribute_integer(const std::filesystem::path& file, std::string_view name);
std::string read_attribute_string(const std::filesystem::path& file, std::string_view name);

}  // namespace quicksand::io
