#include "quicksand/tfm/run_two_fluid.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "quicksand/errors.hpp"
#include "quicksand/format.hpp"
#include "quicksand/fluid/field_view.hpp"
#include "quicksand/protocol/pressure_protocol.hpp"
#include "quicksand/io/checkpoint.hpp"
#include "quicksand/io/run_output.hpp"
#include "quicksand/run/run.hpp"

namespace quicksand::tfm {
namespace {

// The two-fluid model as the outputs read it.
class TwoFluidFields final : public io::FlowFields {
 public:
  explicit TwoFluidFields(TwoFluidModel& model) : model_(model) {}
  const StaggeredGrid& grid() const override { return model_.grid(); }
  const FlowState& state() const override { return model_.state(); }
  Vec hydrostatic_pressure() const override { return model_.hydrostatic_pressure(); }
  void update_coefficients() override { model_.update_coefficients(); }
  Vec solids_pressure() const override { return model_.coefficients().solids_pressure; }
  Vec drag() const override { return model_.coefficients().drag; }
  Vec granular_temperature() const override { return model_.granular_temperature(); }

 private:
  TwoFluidModel& model_;
};

// The bed as the protocol sees it: height and porosity from the solids' centroid (the same
// reading CFD-DEM makes of its particles), the fastest solids velocity on a face between two
// cells that both hold solids (a face above a bed's surface carries no solids, and its solids
// velocity means nothing), and with a protocol the discharge through its patch.
run::BedReading bed_state(const io::FlowFields& fields, Vec local_fractions, const scene::Scene& scene) {
  const StaggeredGrid& grid = fields.grid();
  const int dimension = grid.dimension(), vertical = dimension - 1, phases = grid.phases();
  std::array<double, 3> local{0.0, 0.0, 0.0};  // solids volume, its moment, fastest speed
  QS_CHECK(DMGlobalToLocal(grid.phase_dm(), fields.state().fractions, INSERT_VALUES, local_fractions));
  {
    FieldView eps(grid.phase_dm(), local_fractions, true);
    std::array<std::optional<FieldView>, 3> u;
    for (int a = 0; a < dimension; ++a) u[static_cast<std::size_t>(a)].emplace(grid.phase_dm(), fields.state().velocity[a], false);
    for_each_owned(grid, [&](const GridIndex& c) {
      if (!grid.is_cell(c)) return;
      double solids = 0.0;
      for (int m = 1; m < phases; ++m) solids += eps(c, m);
      const double volume = solids * grid.volume(c);
      local[0] += volume;
      local[1] += volume * grid.centre(vertical, c[vertical]);
      for (int m = 1; m < phases; ++m) {
        if (eps(c, m) < 1e-3) continue;
        for (int a = 0; a < dimension; ++a) {
          // The cell's high face along a, where the next cell holds this solid too.
          const GridIndex next = shifted(c, a, 1);
          if (!grid.is_cell(next) && !grid.periodic(a)) continue;
          if (eps(next, m) < 1e-3) continue;
          local[2] = std::max(local[2], std::abs((*u[static_cast<std::size_t>(a)])(c, m)));
        }
      }
    });
  }
  std::array<double, 2> sums{};
  QS_CHECK(MPI_Allreduce(local.data(), sums.data(), 2, MPI_DOUBLE, MPI_SUM, grid.comm()));
  double fastest = 0.0;
  QS_CHECK(MPI_Allreduce(&local[2], &fastest, 1, MPI_DOUBLE, MPI_MAX, grid.comm()));
  double area = 1.0;
  for (int a = 0; a < dimension; ++a)
    if (a != vertical) area *= scene.domain.length[static_cast<std::size_t>(a)];
  run::BedReading bed;
  bed.height = sums[0] > 0.0 ? protocol::bed_height(scene.domain.origin[static_cast<std::size_t>(vertical)], sums[1] / sums[0]) : 0.0;
  bed.porosity = bed.height > 0.0 ? protocol::bed_porosity(sums[0], area, bed.height) : 1.0;
  bed.fastest_speed = fastest;
  // The fractions scattered above.
  if (scene.protocol.enabled) bed.discharge = io::discharge_velocity(fields, local_fractions, scene.protocol.patch_index);
  return bed;
}

RunSummary summarise(const numerics::TimeStepController& clock, const StaggeredGrid& grid, long cells, long linear_iterations,
                     long clipped_fractions, double start_time, double setup_seconds, double loop_seconds, long field_outputs) {
  const numerics::TimeStepStatistics& s = clock.statistics();
  RunSummary r;
  r.cells = cells;
  QS_CHECK(MPI_Comm_size(grid.comm(), &r.ranks));
  r.steps = s.steps;
  r.retries = s.retries;
  r.outer_iterations_per_step = s.outer_iterations_per_step();
  r.linear_iterations_per_step = s.steps > 0 ? static_cast<double>(linear_iterations) / static_cast<double>(s.steps) : 0.0;
  r.clipped_fractions = clipped_fractions;
  r.mean_dt = s.mean_dt();
  r.min_dt = s.min_dt;
  r.max_dt = s.max_dt;
  r.start_time = start_time;
  r.end_time = clock.time();
  r.setup_seconds = setup_seconds;
  r.wall_seconds = loop_seconds;
  r.microseconds_per_cell_step =
      s.steps > 0 && cells > 0 ? 1e6 * loop_seconds / (static_cast<double>(cells) * static_cast<double>(s.steps)) : 0.0;
  r.wall_per_simulated_second = r.end_time > start_time ? loop_seconds / (r.end_time - start_time) : 0.0;
  r.field_outputs = field_outputs;
  return r;
}

void print_run_header(const scene::Scene& scene, const scene::TimeControl& time, const io::RunOutput& output, int ranks,
                      double initial_mass_change, double start_time) {
  std::string mesh;
  for (int a = 0; a < scene.domain.dimension; ++a) mesh += (a ? " x " : "") + std::to_string(scene.mesh.axes[a].cells());
  std::cout << "quicksand run: " << (scene.title.empty() ? scene.file.string() : scene.title) << "\n"
            << "  two-fluid model, " << scene.domain.dimension << "D, " << scene.mesh.cell_count() << " cells (" << mesh << "), "
            << scene.solids.size() << " solid phase" << (scene.solids.size() == 1 ? "" : "s") << ", " << ranks << " rank"
            << (ranks == 1 ? "" : "s") << "\n"
            << "  t = " << start_time << " -> " << time.end << " s, dt = " << time.dt << " s"
            << (time.adaptive ? " (adaptive, " + formatted("%g", time.dt_min) + " .. " + formatted("%g", time.dt_max) + " s)"
                              : " (fixed)")
            << "\n  output: " << scene.output.directory.string() << ", fields every " << scene.output.fields_every << " s:";
  for (const auto& q : output.field_quantities()) std::cout << " " << q.name;
  std::cout << "; " << scene.output.probes.size() << " probe" << (scene.output.probes.size() == 1 ? "" : "s") << ", "
            << scene.output.monitors.size() << " monitor" << (scene.output.monitors.size() == 1 ? "" : "s") << "\n";
  if (start_time > 0.0)
    std::cout << "  restarted from " << io::checkpoint_path(scene.output.directory).string() << " at t = " << formatted("%.9g", start_time)
              << " s\n";
  // An equilibrium bed's fractions are the balance's, not the regions' eps_s: say by how much.
  else if (scene.initial.bed_state == scene::BedState::equilibrium && initial_mass_change != 0.0)
    std::cout << "  initial bed: balanced against its buoyant weight (bed_state = \"equilibrium\"): solids mass "
              << formatted("%+.3g", 100.0 * initial_mass_change) << "% against the regions' eps_s\n";
  std::cout << std::flush;
}

constexpr const char* engine_name = "two-fluid";

// The two-fluid model as a run's engine: its clock the adaptive time step controller, which lands
// on output times and retries a failed step at half its size.
class TwoFluidEngine final : public run::Engine {
 public:
  TwoFluidEngine(const scene::Scene& scene, const run::Start& start)
      : scene_(scene), time_(start.time), talk_(start.talk), model_(PETSC_COMM_WORLD, scene), fields_(model_),
        clock_(start.time, scene.numerics.max_outer_iterations, 0.0, policy()) {
    if (start.checkpoint) {
      const io::CheckpointRecord& checkpoint = *start.checkpoint;
      io::read_checkpoint_vectors(checkpoint.file, model_.grid().comm(), model_.checkpoint_vectors());
      model_.restore(checkpoint);
      clock_.resume({checkpoint.number("time"), checkpoint.number("time_carry"), checkpoint.number("dt")});
    }
    QS_CHECK(DMCreateLocalVector(model_.grid().phase_dm(), local_fractions_.out()));
  }

  io::FlowFields& fields() override { return fields_; }
  double time() const override { return clock_.time(); }
  bool finished() const override { return clock_.finished(); }
  std::size_t add_output_schedule(double every) override { return clock_.add_output_schedule(every); }
  bool output_due(std::size_t schedule) override { return clock_.output_due(schedule); }

  run::StepTaken step() override {
    for (;;) {
      const double dt = clock_.next_dt();
      const StepReport report = model_.advance(dt);
      linear_iterations_ += static_cast<long>(report.linear_iterations);
      clipped_fractions_ += report.clipped_fractions;
      if (report.converged) {
        clock_.accept(report.outer_iterations);
        return {false, {}, dt, report.outer_iterations};
      }
      // The model restored the start of the step.
      if (clock_.reject(report.failure_kind, report.outer_iterations, report.failure) == numerics::AfterFailure::give_up)
        return {true, clock_.give_up_message(), dt, report.outer_iterations};
      if (talk_)
        std::cout << "  step at t = " << formatted("%.5g", clock_.time()) << " s with dt = " << formatted("%.2g", dt) << " s failed after "
                  << report.outer_iterations << " outer iterations (" << report.failure << "); retrying with dt = "
                  << formatted("%.2g", clock_.next_dt()) << " s" << std::endl;
    }
  }

  run::BedReading bed() override { return bed_state(fields_, local_fractions_, scene_); }
  void set_patch_pressure(int patch, double pressure) override { model_.set_patch_pressure(patch, pressure); }

  void print_header(const io::RunOutput& output, double start_time) const override {
    int ranks = 1;
    QS_CHECK(MPI_Comm_size(model_.grid().comm(), &ranks));
    print_run_header(scene_, time_, output, ranks, model_.initial_mass_change(), start_time);
  }
  std::string summary(const run::RunTimes& times) const override {
    RunSummary summary = summarise(clock_, model_.grid(), scene_.mesh.cell_count(), linear_iterations_, clipped_fractions_,
                                   times.start_time, times.setup_seconds, times.loop_seconds, times.field_outputs);
    summary.protocol = times.protocol;
    return summary.text();
  }
  std::string progress_suffix() const override {
    const long retries = clock_.statistics().retries;
    return retries > 0 ? "  (" + std::to_string(retries) + " retried)" : std::string();
  }

  // Besides the model's own: the clock's position (its summation carry and step size).
  void save(io::CheckpointRecord& record) override {
    const numerics::TimeStepController::Position position = clock_.position();
    record.set("time_carry", position.time_carry);
    record.set("dt", position.dt);
    model_.save(record);
  }
  std::vector<io::CheckpointVector> checkpoint_vectors() override { return model_.checkpoint_vectors(); }

 private:
  // Grow the step after any step that converged in half the allowed outer iterations: on the
  // benchmark jet this lets dt reach dt_max (mean 7.8e-4 s against 2.3e-4 s with a third) for
  // 19.5 instead of 16.5 iterations a step, a third of the wall time per simulated second.
  static numerics::TimeStepPolicy policy() {
    numerics::TimeStepPolicy policy;
    policy.growth_iteration_fraction = 0.5;
    return policy;
  }

  const scene::Scene& scene_;
  scene::TimeControl time_;
  bool talk_;
  TwoFluidModel model_;
  TwoFluidFields fields_;
  numerics::TimeStepController clock_;
  OwnedVec local_fractions_;
  long linear_iterations_ = 0, clipped_fractions_ = 0;
};

}  // namespace

std::string RunSummary::text() const {
  return std::to_string(cells) + " cells, " + std::to_string(steps) + " steps (" + std::to_string(retries) + " retried), " +
         formatted("%.1f", outer_iterations_per_step) + " outer and " + formatted("%.1f", linear_iterations_per_step) +
         " linear iterations per step, " + std::to_string(clipped_fractions) + " solids fractions clipped at zero, dt mean " + formatted("%.2g", mean_dt) + " s (" + formatted("%.2g", min_dt) + " .. " +
         formatted("%.2g", max_dt) + " s), t = " + formatted("%g", start_time) + " -> " + formatted("%g", end_time) + " s, wall " +
         formatted("%.3g", wall_seconds) + " s (set-up " + formatted("%.2g", setup_seconds) + " s), " +
         formatted("%.3g", microseconds_per_cell_step) + " us per cell per step, " + formatted("%.3g", wall_per_simulated_second) +
         " wall s per simulated s, " + std::to_string(ranks) + (ranks == 1 ? " rank" : " ranks") +
         (protocol.empty() ? "" : ", protocol: " + protocol);
}


std::string run_two_fluid(const scene::Scene& scene, const RunOptions& options) {
  return run::run_scene(scene, options, engine_name,
                        [&](const run::Start& start) { return std::make_unique<TwoFluidEngine>(scene, start); });
}

}  // namespace quicksand::tfm
