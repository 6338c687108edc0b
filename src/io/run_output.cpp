#include "quicksand/io/run_output.hpp"

#include "quicksand/io/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <cerrno>
#include <cstring>
#include <regex>
#include <stdexcept>
#include <system_error>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "quicksand/errors.hpp"
#include "quicksand/fluid/field_view.hpp"

namespace quicksand::io {
namespace {

constexpr const char* axis_suffix[3] = {"x", "y", "z"};

}  // namespace

void on_rank_zero(MPI_Comm comm, const std::function<void()>& work) {
  int rank = 0;
  QS_CHECK(MPI_Comm_rank(comm, &rank));
  std::string error;
  int failed = 0;  // 1: an error; 2: an output error, which every rank throws as such
  if (rank == 0) {
    try {
      work();
    } catch (const OutputError& e) {
      error = e.what();
      failed = 2;
    } catch (const std::exception& e) {
      error = e.what();
      failed = 1;
    }
  }
  QS_CHECK(MPI_Bcast(&failed, 1, MPI_INT, 0, comm));
  if (failed == 0) return;
  int length = static_cast<int>(error.size());
  QS_CHECK(MPI_Bcast(&length, 1, MPI_INT, 0, comm));
  error.resize(static_cast<std::size_t>(length));
  QS_CHECK(MPI_Bcast(error.data(), length, MPI_CHAR, 0, comm));
  if (failed == 2) throw OutputError(error);
  throw std::runtime_error(error);
}

OutputDirectoryLock::~OutputDirectoryLock() {
  if (descriptor_ >= 0) ::close(descriptor_);  // closing releases the flock
}

OutputDirectoryLock prepare_output_directory(const scene::Scene& scene, const RunOptions& options, MPI_Comm comm) {
  const bool overwrite = options.overwrite;
  namespace fs = std::filesystem;
  int rank = 0;
  QS_CHECK(MPI_Comm_rank(comm, &rank));
  const fs::path& directory = scene.output.directory;
  // 0: fine; 1: holds an earlier run's .xmf; 2: not a directory; 3: cannot be cleaned; 4: cannot
  // be made or written in; 6: another run holds it; 7: holds no checkpoint to restart from.
  // (An empty name is refused with the scene.)
  int verdict = 0;
  std::string detail;
  int descriptor = -1;
  if (rank == 0) {
    std::error_code error;
    if (fs::exists(directory, error) && !fs::is_directory(directory, error)) {
      verdict = 2;
    } else if (fs::create_directories(directory, error); error) {
      verdict = 4;
      detail = error.message();
    } else {
      // The lock, before anything of an earlier run is looked at or removed.
      const fs::path lock = directory / ".quicksand.lock";
      descriptor = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
      if (descriptor < 0) {
        verdict = 4;
        detail = std::string("cannot write a file in it: ") + std::strerror(errno);
      } else if (::flock(descriptor, LOCK_EX | LOCK_NB) != 0) {
        verdict = 6;
        char holder[32] = "";
        const ssize_t read = ::pread(descriptor, holder, sizeof holder - 1, 0);
        detail = read > 0 ? "process " + std::string(holder, static_cast<std::size_t>(read)) : "another process";
        while (!detail.empty() && (detail.back() == '\n' || detail.back() == ' ')) detail.pop_back();
      }
    }
    if (verdict == 0 && options.restart) {
      // A restart continues the earlier run's files, which the run's writers trim to the checkpoint.
      if (!fs::is_regular_file(checkpoint_path(directory), error)) verdict = 7;
    } else if (verdict == 0) {
      std::vector<fs::path> xmf;
      for (const auto& entry : fs::directory_iterator(directory, error))
        if (entry.path().extension() == ".xmf") xmf.push_back(entry.path());
      if (!xmf.empty() && !overwrite) {
        verdict = 1;
        detail = xmf.front().filename().string();
      } else if (overwrite) {
        // Every file a run of either engine writes, and nothing else (a saved DEM packing,
        // packing.txt, is an input the next run may reuse; a user's own files stay): the field and
        // particle series, and the probes', monitors', measurement regions', DEM and protocol
        // CSVs, whose stale copies would otherwise sit beside the new run's as if it wrote them.
        static const std::regex series(
            R"(((fields|particles)(\.xmf|_[0-9]{6,}\.h5)|(probe|monitor|region)_.+\.csv|dem\.csv|protocol\.csv)(\.part)?)");
        for (const auto& entry : fs::directory_iterator(directory, error))
          if (std::regex_match(entry.path().filename().string(), series) && !fs::remove(entry.path(), error)) {
            verdict = 3;
            detail = entry.path().string() + ": " + error.message();
          }
      }
    }
    if (verdict == 0) {
      // This run's process id in the lock file, for the message of a run refused while it lasts;
      // written only once the directory is this run's (a refused run writes nothing), and the
      // check that the directory takes what the run will write.
      const std::string pid = std::to_string(::getpid()) + "\n";
      if (::ftruncate(descriptor, 0) != 0 || ::pwrite(descriptor, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
        verdict = 4;
        detail = std::string("cannot write a file in it: ") + std::strerror(errno);
      }
    }
  }
  OutputDirectoryLock held(verdict == 0 ? descriptor : -1);
  if (verdict != 0 && descriptor >= 0) ::close(descriptor);
  QS_CHECK(MPI_Bcast(&verdict, 1, MPI_INT, 0, comm));
  if (verdict == 0) return held;
  int length = static_cast<int>(detail.size());
  QS_CHECK(MPI_Bcast(&length, 1, MPI_INT, 0, comm));
  detail.resize(static_cast<std::size_t>(length));
  QS_CHECK(MPI_Bcast(detail.data(), length, MPI_CHAR, 0, comm));
  const std::string value = "\"" + directory.string() + "\"";
  switch (verdict) {
    case 1:
      throw InputError({scene.file.string()}, "output.directory", value,
                       "holds the outputs of an earlier run (" + detail + "); refusing to write over them",
                       "a new directory, one without .xmf files, or `quicksand run --overwrite` to replace them");
    case 2: throw InputError({scene.file.string()}, "output.directory", value, "exists and is not a directory", "a directory");
    case 4:
      throw InputError({scene.file.string()}, "output.directory", value, "cannot be made or written in (" + detail + ")",
                       "a directory this user may create and write");
    case 6:
      throw InputError({scene.file.string()}, "output.directory", value,
                       "another quicksand run is writing into it (" + detail + ")", "a directory no other run is using");
    case 7:
      throw InputError({scene.file.string()}, "output.directory", value,
                       "holds no checkpoint.h5 to restart from (--restart)",
                       "the directory of a run that wrote a checkpoint ([output] checkpoint_every), or a run without --restart");
    default:
      throw InputError({scene.file.string()}, "output.directory", value,
                       "cannot remove the earlier run's outputs (" + detail + ")", "a directory this user may write");
  }
}

std::string file_name_safe(const std::string& name) {
  std::string safe = name;
  for (char& c : safe)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.'))
      c = '_';
  return safe.empty() ? "_" : safe;
}

RankZeroGather::RankZeroGather(DM dm) : dm_(dm) {
  QS_CHECK(DMDACreateNaturalVector(dm, natural_.out()));
  QS_CHECK(VecScatterCreateToZero(natural_, scatter_.out(), gathered_.out()));
}

void RankZeroGather::gather(Vec global, std::vector<double>& out) {
  QS_CHECK(DMDAGlobalToNaturalBegin(dm_, global, INSERT_VALUES, natural_));
  QS_CHECK(DMDAGlobalToNaturalEnd(dm_, global, INSERT_VALUES, natural_));
  QS_CHECK(VecScatterBegin(scatter_, natural_, gathered_, INSERT_VALUES, SCATTER_FORWARD));
  QS_CHECK(VecScatterEnd(scatter_, natural_, gathered_, INSERT_VALUES, SCATTER_FORWARD));
  PetscInt size = 0;
  QS_CHECK(VecGetLocalSize(gathered_, &size));
  if (size == 0) return;
  const PetscScalar* values = nullptr;
  QS_CHECK(VecGetArrayRead(gathered_, &values));
  out.assign(values, values + size);
  QS_CHECK(VecRestoreArrayRead(gathered_, &values));
}

std::vector<OutputQuantity> output_quantities(const scene::Scene& scene, const std::vector<std::string>& fields) {
  using Source = OutputQuantity::Source;
  const int dimension = scene.domain.dimension;
  std::vector<OutputQuantity> quantities;
  auto add = [&](OutputQuantity q) {
    for (const auto& existing : quantities)
      if (existing.name == q.name) return;
    quantities.push_back(std::move(q));
  };
  for (const std::string& field : fields) {
    for (std::size_t s = 0; s < scene.solids.size(); ++s) {
      const std::string solid = file_name_safe(scene.solids[s].name);
      const int phase = static_cast<int>(s) + 1;
      if (field == "eps_s") add({"eps_s_" + solid, "1", Source::fraction, phase});
      if (field == "p_s") add({"p_s_" + solid, "Pa", Source::solids_pressure, phase});
      if (field == "beta") add({"beta_" + solid, "kg/(m3 s)", Source::drag, phase});
      if (field == "theta") add({"theta_" + solid, "m2/s2", Source::granular_temperature, phase});
      if (field == "u_s")
        for (int a = 0; a < dimension; ++a) add({"u_s_" + solid + "_" + axis_suffix[a], "m/s", Source::velocity, phase, a});
    }
    if (field == "eps_f") add({"eps_f", "1", Source::fraction, 0});
    if (field == "p") add({"p", "Pa", Source::pressure});
    if (field == "p_excess") add({"p_excess", "Pa", Source::excess_pressure});
    if (field == "u_f")
      for (int a = 0; a < dimension; ++a) add({std::string("u_f_") + axis_suffix[a], "m/s", Source::velocity, 0, a});
  }
  return quantities;
}

std::vector<OutputQuantity> RunOutput::available(const FlowFields& model, const std::vector<std::string>& names) {
  using Source = OutputQuantity::Source;
  std::vector<OutputQuantity> kept;
  for (OutputQuantity& q : output_quantities(scene_, names)) {
    const bool missing = (q.source == Source::solids_pressure && model.solids_pressure() == nullptr) ||
                         (q.source == Source::drag && model.drag() == nullptr) ||
                         (q.source == Source::granular_temperature && model.granular_temperature() == nullptr);
    if (!missing) {
      kept.push_back(std::move(q));
    } else if (std::find(omitted_.begin(), omitted_.end(), q.name) == omitted_.end()) {
      omitted_.push_back(q.name);
    }
  }
  return kept;
}

RunOutput::RunOutput(const FlowFields& model, const scene::Scene& scene, std::optional<OutputRestart> restart)
    : grid_(model.grid()),
      scene_(scene),
      phases_(model.grid().phases()),
      cell_gather_(model.grid().cell_dm()),
      phase_gather_(model.grid().phase_dm()) {
  QS_CHECK(MPI_Comm_rank(grid_.comm(), &rank_));
  for (int a = 0; a < 3; ++a) {
    points_[a] = grid_.points(a);
    first_[a] = grid_.first_cell(a);
    cells_[a] = grid_.last_cell(a) - grid_.first_cell(a) + 1;
  }
  cell_gather_.gather(model.hydrostatic_pressure(), hydrostatic_);
  QS_CHECK(DMCreateLocalVector(grid_.phase_dm(), local_fractions_.out()));

  const auto& out = scene.output;
  field_quantities_ = available(model, out.fields);
  const int dimension = grid_.dimension();
  const auto& axes = scene.mesh.axes;

  // Probes: the samplers on every rank (cheap, and a bad probe fails everywhere alike).
  for (const scene::Probe& probe : out.probes) {
    ProbeOutput p;
    p.quantities = available(model, probe.fields);
    std::array<std::vector<double>, 3> nodes{axes[0].nodes, axes[1].nodes, axes[2].nodes};
    ProbeSampler::Vector from = probe.from, to = probe.to;
    if (dimension == 2) {
      // One layer of cells across z: the point's z only has to lie inside it.
      from[2] = to[2] = 0.5 * (nodes[2].front() + nodes[2].back());
    }
    p.sampler = std::make_unique<ProbeSampler>(nodes, from, to, probe.points);
    probes_.push_back(std::move(p));
  }
  for (const scene::Monitor& monitor : out.monitors) {
    int patch = -1;
    for (std::size_t i = 0; i < scene.patches.size(); ++i)
      if (scene.patches[i].name == monitor.patch) patch = static_cast<int>(i);
    if (patch < 0) throw std::invalid_argument("monitor " + monitor.name + ": no patch \"" + monitor.patch + "\"");
    const scene::Patch& p = scene.patches[static_cast<std::size_t>(patch)];
    // The next sampling time after the restart's, as write_monitors sets it after sampling.
    const double next_time = restart && monitor.every > 0.0 ? (std::floor(restart->time / monitor.every + 1e-9) + 1.0) * monitor.every : 0.0;
    monitors_.push_back({patch, p.axis, p.high_side, monitor.every, next_time, std::nullopt});
  }
  std::optional<CsvRestart> rows_kept;
  if (restart) rows_kept = CsvRestart{restart->time};

  on_rank_zero(grid_.comm(), [&] {
    RectilinearGrid writer_grid{axes[0].nodes, axes[1].nodes, dimension == 3 ? axes[2].nodes : std::vector<double>{}};
    field_writer_.emplace(out.directory, "fields", writer_grid);
    if (restart) field_writer_->keep_earlier_outputs(restart->step);
    for (std::size_t i = 0; i < probes_.size(); ++i) {
      const scene::Probe& probe = out.probes[i];
      ProbeOutput& p = probes_[i];
      std::vector<std::array<double, 3>> points;
      for (int k = 0; k < p.sampler->points(); ++k) {
        auto x = p.sampler->point(k);
        if (dimension == 2) x[2] = 0.0;
        points.push_back(x);
      }
      for (const OutputQuantity& q : p.quantities)
        p.writers.emplace_back(out.directory / ("probe_" + file_name_safe(probe.name) + "_" + q.name + ".csv"),
                               CsvColumn{q.name, q.units}, points, rows_kept);
    }
    const bool two_d = dimension == 2;
    const std::vector<CsvColumn> columns{{"fluid_mass_flow", two_d ? "kg/(m s)" : "kg/s"},
                                             {"fluid_volume_flow", two_d ? "m2/s" : "m3/s"},
                                             {"solids_mass_flow", two_d ? "kg/(m s)" : "kg/s"}};
    for (std::size_t i = 0; i < monitors_.size(); ++i)
      monitors_[i].writer.emplace(out.directory / ("monitor_" + file_name_safe(out.monitors[i].name) + ".csv"), columns, rows_kept);
  });
  if (restart) {
    // The state at the restart time is on disk when the checkpointed run wrote its fields there.
    int written = 0;
    on_rank_zero(grid_.comm(), [&] { written = std::filesystem::exists(field_writer_->file_path(restart->step)) ? 1 : 0; });
    QS_CHECK(MPI_Bcast(&written, 1, MPI_INT, 0, grid_.comm()));
    if (written) last_field_time_ = restart->time;
  }
}

PetscInt RunOutput::face_grid_index(int axis, PetscInt f) const {
  // Writer face f lies between cells f - 1 and f: the high face of grid cell first + f - 1.
  if (grid_.periodic(axis)) return f == 0 ? cells_[axis] - 1 : f - 1;
  return first_[axis] - 1 + f;
}

void RunOutput::gather(FlowFields& model, const std::vector<OutputQuantity>& quantities) {
  using Source = OutputQuantity::Source;
  bool pressure = false, fractions = false, solids_pressure = false, drag = false, theta = false;
  std::array<bool, 3> velocity{};
  for (const OutputQuantity& q : quantities) {
    switch (q.source) {
      case Source::pressure:
      case Source::excess_pressure: pressure = true; break;
      case Source::fraction: fractions = true; break;
      case Source::solids_pressure: solids_pressure = true; break;
      case Source::drag: drag = true; break;
      case Source::granular_temperature: theta = true; break;
      case Source::velocity: velocity[q.axis] = true; break;
    }
  }
  // The coefficients at the state being written (after a step they are those of its last
  // iterate but one, after a failed try those of the refused iterate).
  if (solids_pressure || drag || theta) model.update_coefficients();
  const FlowState& state = model.state();
  if (pressure) cell_gather_.gather(state.pressure, pressure_);
  if (fractions) phase_gather_.gather(state.fractions, fractions_);
  if (solids_pressure) phase_gather_.gather(model.solids_pressure(), solids_pressure_);
  if (drag) phase_gather_.gather(model.drag(), drag_);
  if (theta) phase_gather_.gather(model.granular_temperature(), granular_temperature_);
  for (int a = 0; a < grid_.dimension(); ++a)
    if (velocity[a]) phase_gather_.gather(state.velocity[a], velocity_[a]);
}

void RunOutput::cell_values(const OutputQuantity& q, std::vector<double>& out) const {
  using Source = OutputQuantity::Source;
  out.resize(static_cast<std::size_t>(cells_[0] * cells_[1] * cells_[2]));
  const std::size_t dof = static_cast<std::size_t>(phases_), phase = static_cast<std::size_t>(q.phase);
  std::size_t n = 0;
  for (PetscInt k = first_[2]; k < first_[2] + cells_[2]; ++k)
    for (PetscInt j = first_[1]; j < first_[1] + cells_[1]; ++j)
      for (PetscInt i = first_[0]; i < first_[0] + cells_[0]; ++i) {
        const std::size_t point = natural_index(i, j, k);
        double value = 0;
        switch (q.source) {
          case Source::fraction: value = fractions_[point * dof + phase]; break;
          case Source::pressure: value = pressure_[point]; break;
          case Source::excess_pressure: value = pressure_[point] - hydrostatic_[point]; break;
          case Source::solids_pressure: value = solids_pressure_[point * dof + phase]; break;
          case Source::drag: value = drag_[point * dof + phase]; break;
          case Source::granular_temperature: value = granular_temperature_[point * dof + phase]; break;
          case Source::velocity: {
            // The mean of the cell's two faces, as the field writer averages them.
            GridIndex high{i, j, k};
            GridIndex low = shifted(high, q.axis, -1);
            if (grid_.periodic(q.axis) && low[q.axis] < 0) low[q.axis] += points_[q.axis];
            const auto& u = velocity_[q.axis];
            value = 0.5 * (u[natural_index(low.i(), low.j(), low.k()) * dof + phase] + u[natural_index(i, j, k) * dof + phase]);
            break;
          }
        }
        out[n++] = value;
      }
}

void RunOutput::face_values(const OutputQuantity& q, std::vector<double>& out) const {
  std::array<PetscInt, 3> count = cells_;
  count[q.axis] += 1;
  out.resize(static_cast<std::size_t>(count[0] * count[1] * count[2]));
  const std::size_t dof = static_cast<std::size_t>(phases_), phase = static_cast<std::size_t>(q.phase);
  const auto& u = velocity_[q.axis];
  std::size_t n = 0;
  for (PetscInt k = 0; k < count[2]; ++k)
    for (PetscInt j = 0; j < count[1]; ++j)
      for (PetscInt i = 0; i < count[0]; ++i) {
        GridIndex g{first_[0] + i, first_[1] + j, first_[2] + k};
        g[q.axis] = face_grid_index(q.axis, GridIndex{i, j, k}[q.axis]);
        out[n++] = u[natural_index(g.i(), g.j(), g.k()) * dof + phase];
      }
}

void RunOutput::write_fields(FlowFields& model, double time, long step) {
  gather(model, field_quantities_);
  on_rank_zero(grid_.comm(), [&] {
    Snapshot snapshot = field_writer_->begin(time, step);
    for (const OutputQuantity& q : field_quantities_) {
      if (q.source == OutputQuantity::Source::velocity) {
        face_values(q, values_);
        snapshot.add_face_field(static_cast<Axis>(q.axis), q.name, q.units, values_);
      } else {
        cell_values(q, values_);
        snapshot.add_cell_field(q.name, q.units, values_);
      }
    }
    snapshot.finish();
  });
  ++field_outputs_;
  last_field_time_ = time;
}

void RunOutput::write_probe(FlowFields& model, std::size_t probe, double time) {
  ProbeOutput& p = probes_.at(probe);
  gather(model, p.quantities);
  on_rank_zero(grid_.comm(), [&] {
    sampled_.resize(static_cast<std::size_t>(p.sampler->points()));
    for (std::size_t i = 0; i < p.quantities.size(); ++i) {
      cell_values(p.quantities[i], values_);
      p.sampler->sample(values_, sampled_);
      p.writers[i].write(time, sampled_);
    }
  });
}

void RunOutput::write_monitors(const FlowFields& model, double time, bool force) {
  bool scattered = false;
  for (MonitorOutput& m : monitors_) {
    // Every rank decides alike (the same clock), so the reductions below match.
    const bool due = force || m.every == 0.0 || time + 1e-9 * m.every >= m.next_time;
    if (!due) continue;
    if (m.every > 0.0) m.next_time = (std::floor(time / m.every + 1e-9) + 1.0) * m.every;
    if (!scattered) {
      QS_CHECK(DMGlobalToLocal(grid_.phase_dm(), model.state().fractions, INSERT_VALUES, local_fractions_));
      scattered = true;
    }
    const std::array<double, 3> local = patch_flow_rates(model, local_fractions_, m.patch);
    std::array<double, 3> rates{};
    QS_CHECK(MPI_Allreduce(local.data(), rates.data(), 3, MPI_DOUBLE, MPI_SUM, grid_.comm()));
    on_rank_zero(grid_.comm(), [&] { m.writer->write(time, rates); });
  }
}

double discharge_velocity(const FlowFields& model, Vec local_fractions, int patch) {
  const std::array<double, 3> rates = patch_flow_rates(model, local_fractions, patch);
  double volume_flow = 0.0;
  QS_CHECK(MPI_Allreduce(&rates[1], &volume_flow, 1, MPI_DOUBLE, MPI_SUM, model.grid().comm()));
  const scene::Patch& p = model.grid().scene().patches.at(static_cast<std::size_t>(patch));
  return volume_flow / ((p.range_a[1] - p.range_a[0]) * (p.range_b[1] - p.range_b[0]));
}

std::array<double, 3> patch_flow_rates(const FlowFields& model, Vec local_fractions, int patch) {
  const StaggeredGrid& grid = model.grid();
  const scene::Scene& scene = grid.scene();
  const scene::Patch& p = scene.patches.at(static_cast<std::size_t>(patch));
  const int axis = p.axis, phases = grid.phases();
  // The patch's faces: face 0 (stored at the low boundary cell) or face n (at the last cell).
  const PetscInt face_index = p.high_side ? grid.last_cell(axis) : 0;
  const double inward = p.high_side ? -1.0 : 1.0;
  FieldView eps(grid.phase_dm(), local_fractions, true);
  FieldView u(grid.phase_dm(), model.state().velocity[axis], false);
  std::array<double, 3> rates{};
  for_each_owned(grid, [&](const GridIndex& face) {
    if (face[axis] != face_index || grid.patch_index(axis, face) != patch) return;
    const GridIndex outside = p.high_side ? shifted(face, axis, 1) : face;
    const GridIndex inside = p.high_side ? face : shifted(face, axis, 1);
    const double area = grid.face_area(axis, inside);
    for (int m = 0; m < phases; ++m) {
      const double velocity = inward * u(face, m);
      const double upwind = velocity > 0 ? eps(outside, m) : eps(inside, m);
      const double volume_flow = upwind * velocity * area;
      if (m == 0) {
        rates[0] += scene.fluid.density * volume_flow;
        rates[1] += volume_flow;
      } else {
        rates[2] += scene.solids[static_cast<std::size_t>(m - 1)].density * volume_flow;
      }
    }
  });
  return rates;
}

}  // namespace quicksand::io
