#pragma once
// The fluid-side outputs of a run, the same for the two-fluid model and for CFD-DEM so that the
// two engines' files compare column by column (see include/quicksand/tfm/run_two_fluid.hpp for
// the files and their names): fields, line probes and patch monitors. The distributed state is
// gathered on rank 0 for the serial writers, and the patch flow rates are summed over the ranks.
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "quicksand/io/csv_writer.hpp"
#include "quicksand/io/field_writer.hpp"
#include "quicksand/io/probe_sampling.hpp"
#include "quicksand/fluid/flow_solver.hpp"
#include "quicksand/grid.hpp"
#include "quicksand/petsc.hpp"
#include "quicksand/run_options.hpp"
#include "quicksand/scene/scene.hpp"

namespace quicksand::io {

// What the outputs read of an engine: its grid, its state and the coefficients at that state.
// The two-fluid model has them all; CFD-DEM's fluid has a deposited solid phase and its drag, but
// no solids pressure or granular temperature (the particles carry their stress by contacts).
class FlowFields {
 public:
  virtual ~FlowFields() = default;
  virtual const StaggeredGrid& grid() const = 0;
  virtual const FlowState& state() const = 0;
  // cell_dm: the hydrostatic pressure of the fluid at rest that p_excess is measured from [Pa].
  virtual Vec hydrostatic_pressure() const = 0;
  // Brings the coefficients below to the current state (before they are written).
  virtual void update_coefficients() = 0;
  // phase_dm, each solid's slot; nullptr where the engine has no such field.
  virtual Vec solids_pressure() const = 0;
  virtual Vec drag() const = 0;
  virtual Vec granular_temperature() const = 0;
};

// A DMDA global vector gathered onto rank 0 in natural ordering (x fastest, then y, then z, the
// dof of a point together), boundary cells included. Collective; created once, reused.
class RankZeroGather {
 public:
  explicit RankZeroGather(DM dm);
  // `out` on rank 0: the values of every point, dof of a point together; left alone elsewhere.
  void gather(Vec global, std::vector<double>& out);

 private:
  DM dm_;
  OwnedVec natural_, gathered_;
  Owned<VecScatter, VecScatterDestroy> scatter_;
};

// One written quantity: a cell field, or one velocity component on its faces.
struct OutputQuantity {
  enum class Source { fraction, pressure, excess_pressure, solids_pressure, drag, granular_temperature, velocity };
  std::string name;   // as in the files: eps_f, eps_s_sand, u_f_x, ...
  std::string units;  // SI, "1" for a fraction
  Source source;
  int phase = 0;      // dof of the phase DM (fluid 0, solids 1..)
  int axis = -1;      // velocity: the face normal
};

// The quantities a list of scene field names stands for.
std::vector<OutputQuantity> output_quantities(const scene::Scene& scene, const std::vector<std::string>& fields);

// Where a restarted run takes up its outputs: the checkpoint's time and accepted step count.
struct OutputRestart {
  double time;
  long step;
};

class RunOutput {
 public:
  // Creates the writers (rank 0) in scene.output.directory; collective.
  // The quantities `model` has no field for are left out (listed by omitted_quantities()).
  // With `restart`, the writers continue the files of the run checkpointed there: the field
  // outputs up to its step stay listed (later ones are removed), the probes' and monitors' CSVs
  // keep their rows up to its time, and the monitors sample again from the time after it.
  RunOutput(const FlowFields& model, const scene::Scene& scene, std::optional<OutputRestart> restart = std::nullopt);

  // Collective. `step` is the number of accepted time steps (it names the .h5).
  void write_fields(FlowFields& model, double time, long step);
  void write_probe(FlowFields& model, std::size_t probe, double time);
  // Samples the monitors whose time has come (all of them with `force`).
  void write_monitors(const FlowFields& model, double time, bool force = false);

  long field_outputs() const { return field_outputs_; }
  double last_field_time() const { return last_field_time_; }
  const std::vector<OutputQuantity>& field_quantities() const { return field_quantities_; }
  // The names asked for (fields and probes) that this engine has no field for.
  const std::vector<std::string>& omitted_quantities() const { return omitted_; }

 private:
  // The quantities of `names` that `model` has, the others added to omitted_.
  std::vector<OutputQuantity> available(const FlowFields& model, const std::vector<std::string>& names);
  // Gathers onto rank 0 what `quantities` need (collective: every rank passes the same list).
  void gather(FlowFields& model, const std::vector<OutputQuantity>& quantities);
  // Rank 0, from the gathered data: the interior cells of a quantity in writer order (x
  // fastest; a velocity averaged from its two faces), and the faces of a velocity component.
  void cell_values(const OutputQuantity& q, std::vector<double>& out) const;
  void face_values(const OutputQuantity& q, std::vector<double>& out) const;
  std::size_t natural_index(PetscInt i, PetscInt j, PetscInt k) const {
    return static_cast<std::size_t>(i + points_[0] * (j + points_[1] * k));
  }
  // The grid index of writer face f (0..n) along an axis.
  PetscInt face_grid_index(int axis, PetscInt f) const;

  const StaggeredGrid& grid_;
  const scene::Scene& scene_;
  int rank_ = 0;
  std::array<PetscInt, 3> points_{}, first_{}, cells_{};
  int phases_ = 1;

  RankZeroGather cell_gather_, phase_gather_;
  std::vector<double> pressure_, fractions_, solids_pressure_, drag_, granular_temperature_, hydrostatic_;
  std::array<std::vector<double>, 3> velocity_;
  std::vector<double> values_, sampled_;

  std::vector<OutputQuantity> field_quantities_;
  std::vector<std::string> omitted_;
  std::optional<FieldWriter> field_writer_;
  long field_outputs_ = 0;
  double last_field_time_ = -1;

  struct ProbeOutput {
    std::vector<OutputQuantity> quantities;
    std::unique_ptr<ProbeSampler> sampler;
    std::vector<LineProbeWriter> writers;  // one per quantity (rank 0)
  };
  std::vector<ProbeOutput> probes_;

  struct MonitorOutput {
    int patch;
    int axis;
    bool high_side;
    double every;
    double next_time;
    std::optional<MonitorWriter> writer;  // rank 0
  };
  std::vector<MonitorOutput> monitors_;
  OwnedVec local_fractions_;
};

// The flow rates into the domain through one patch (rank-local sums; see run_two_fluid.hpp):
// fluid mass [kg/s], fluid volume [m3/s], solids mass [kg/s].
std::array<double, 3> patch_flow_rates(const FlowFields& model, Vec local_fractions, int patch);
// The fluid's volume flow into the domain through a patch over the patch's area: the Darcy
// (superficial) velocity there [m/s]. Collective; `local_fractions` holds the state's fractions,
// scattered to the ghosted vector.
double discharge_velocity(const FlowFields& model, Vec local_fractions, int patch);

// A file-name-safe form of a name: letters, digits, '_', '-' and '.'; anything else becomes '_'.
std::string file_name_safe(const std::string& name);

// An exclusive lock on a run's output directory for as long as the run lasts: flock(2) on
// DIRECTORY/.quicksand.lock, held by rank 0 (the other ranks hold nothing). It goes with the object,
// or with the process: a killed run leaves no lock behind.
class OutputDirectoryLock {
 public:
  OutputDirectoryLock() = default;
  explicit OutputDirectoryLock(int descriptor) : descriptor_(descriptor) {}
  ~OutputDirectoryLock();
  OutputDirectoryLock(OutputDirectoryLock&& other) noexcept : descriptor_(other.descriptor_) { other.descriptor_ = -1; }
  OutputDirectoryLock& operator=(OutputDirectoryLock&&) = delete;
  OutputDirectoryLock(const OutputDirectoryLock&) = delete;
  OutputDirectoryLock& operator=(const OutputDirectoryLock&) = delete;

 private:
  int descriptor_ = -1;
};

// Makes the output directory and locks it against a second run writing into it at the same
// time; refuses (on every rank alike) one that cannot be made or written in, one another run
// holds, and one that holds an earlier run's .xmf unless `overwrite`; then removes that run's
// series (fields_*.h5, particles_*.h5 and their .xmf), which a shorter new run would not
// replace (options.overwrite). A restart (options.restart) needs the directory to hold a
// checkpoint and leaves its files to the run's writers. Collective; decided on rank 0, which
// writes. Throws InputError naming output.directory. Keep the lock for the whole run.
[[nodiscard]] OutputDirectoryLock prepare_output_directory(const scene::Scene& scene, const RunOptions& options, MPI_Comm comm);

// Runs `work` on rank 0 and makes its failure every rank's failure (a std::runtime_error with
// its message), so that a writer that throws on rank 0 does not leave the other ranks waiting
// in the next collective call.
void on_rank_zero(MPI_Comm comm, const std::function<void()>& work);

}  // namespace quicksand::io
