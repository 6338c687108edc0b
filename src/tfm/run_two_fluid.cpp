#include "quicksand/tfm/run_two_fluid.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "quicksand/errors.hpp"
#include "quicksand/format.hpp"
#include "quicksand/fluid/field_view.hpp"
#include "quicksand/protocol/stepped_pressure.hpp"
#include "quicksand/io/checkpoint.hpp"
#include "quicksand/io/run_output.hpp"

namespace quicksand::tfm {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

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
// velocity means nothing), and the discharge through the patch.
struct BedState {
  double height = 0, porosity = 0, fastest_speed = 0, discharge = 0;
};
BedState bed_state(const io::FlowFields& fields, Vec local_fractions, const scene::Scene& scene, int patch) {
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
  BedState bed;
  bed.height = sums[0] > 0.0 ? protocol::bed_height(scene.domain.origin[static_cast<std::size_t>(vertical)], sums[1] / sums[0]) : 0.0;
  bed.porosity = bed.height > 0.0 ? protocol::bed_porosity(sums[0], area, bed.height) : 1.0;
  bed.fastest_speed = fastest;
  bed.discharge = io::discharge_velocity(fields, local_fractions, patch);  // the fractions scattered above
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

void print_header(const scene::Scene& scene, const scene::TimeControl& time, const io::RunOutput& output, int ranks,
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

// What a checkpoint of this driver holds besides the model's own: the clock's position and the
// count of accepted steps (which names the field outputs), and the protocol's state.
constexpr const char* engine_name = "two-fluid";

void write_run_checkpoint(const scene::Scene& scene, TwoFluidModel& model, const numerics::TimeStepController& clock, long step,
                          const std::optional<protocol::SteppedPressure>& steps, double initial_height) {
  const numerics::TimeStepController::Position position = clock.position();
  io::CheckpointRecord record = io::run_checkpoint_record(scene, engine_name, position.time);
  record.set("time_carry", position.time_carry);
  record.set("dt", position.dt);
  record.set("step", static_cast<double>(step));
  if (steps) {
    steps->save(record);
    record.set("protocol.initial_height", initial_height);
  }
  model.save(record);
  io::write_checkpoint(io::checkpoint_path(scene.output.directory), model.grid().comm(), record, model.checkpoint_vectors());
}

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


RunSummary run_two_fluid(const scene::Scene& scene, const RunOptions& options) {
  const Clock::time_point started = Clock::now();
  MPI_Comm comm = PETSC_COMM_WORLD;
  int rank = 0, ranks = 1;
  QS_CHECK(MPI_Comm_rank(comm, &rank));
  QS_CHECK(MPI_Comm_size(comm, &ranks));
  const bool talk = rank == 0 && !options.quiet;

  scene::TimeControl time = scene.time;
  if (options.end_time) {
    const double end = *options.end_time;
    if (!std::isfinite(end) || end <= 0.0)
      throw InputError({"command line"}, "--end", formatted("%g", end), "the run starts at t = 0", "a time > 0 (s)");
    time.end = end;
  }
  const io::OutputDirectoryLock output_lock = io::prepare_output_directory(scene, options, comm);

  TwoFluidModel two_fluid(comm, scene);
  TwoFluidFields model(two_fluid);
  std::optional<io::CheckpointRecord> checkpoint;
  std::optional<io::OutputRestart> output_restart;
  if (options.restart) {
    checkpoint = io::read_run_checkpoint(scene, engine_name, time.end, comm);
    io::read_checkpoint_vectors(checkpoint->file, comm, two_fluid.checkpoint_vectors());
    two_fluid.restore(*checkpoint);
    output_restart = io::OutputRestart{checkpoint->number("time"), static_cast<long>(checkpoint->number("step"))};
  }
  const double start_time = output_restart ? output_restart->time : 0.0;
  // The accepted steps before this run's first: field outputs are named by the run's whole count.
  const long steps_before = output_restart ? output_restart->step : 0;
  io::RunOutput output(model, scene, output_restart);
  // Grow the step after any step that converged in half the allowed outer iterations: on the
  // benchmark jet this lets dt reach dt_max (mean 7.8e-4 s against 2.3e-4 s with a third) for
  // 19.5 instead of 16.5 iterations a step, a third of the wall time per simulated second.
  numerics::TimeStepPolicy policy;
  policy.growth_iteration_fraction = 0.5;
  numerics::TimeStepController clock(time, scene.numerics.max_outer_iterations, 0.0, policy);
  if (checkpoint)
    clock.resume({checkpoint->number("time"), checkpoint->number("time_carry"), checkpoint->number("dt")});
  const std::size_t field_schedule = clock.add_output_schedule(scene.output.fields_every);
  const std::size_t checkpoint_schedule = clock.add_output_schedule(scene.output.checkpoint_every);
  std::vector<std::size_t> probe_schedules;
  for (const auto& probe : scene.output.probes) probe_schedules.push_back(clock.add_output_schedule(probe.every));
  // The stepped-pressure protocol: the first step's pressure from the start.
  std::optional<protocol::SteppedPressure> steps;
  std::optional<protocol::ProtocolWriter> protocol_writer;
  OwnedVec local_fractions;
  double initial_height = 0.0;
  const int vertical = scene.domain.dimension - 1;
  if (scene.protocol.enabled) {
    QS_CHECK(DMCreateLocalVector(two_fluid.grid().phase_dm(), local_fractions.out()));
    steps.emplace(scene.protocol, 0.0);
    if (checkpoint) {
      // The bed's initial height, the heave's reference, is the t = 0 state's: the checkpoint keeps it.
      steps->restore(*checkpoint);
      initial_height = checkpoint->number("protocol.initial_height");
    } else {
      initial_height = bed_state(model, local_fractions, scene, scene.protocol.patch_index).height;
    }
    two_fluid.set_patch_pressure(scene.protocol.patch_index, steps->pressure());
    if (!(initial_height > 0.0))
      throw InputError({scene.file.string()}, "protocol", "", "the protocol watches a bed, and the initial regions hold no solids",
                       "an [[initial.regions]] entry with solids");
    io::on_rank_zero(comm, [&] {
      if (checkpoint)
        protocol_writer.emplace(scene.output.directory / "protocol.csv", std::vector<io::CsvColumn>{}, steps->step());
      else
        protocol_writer.emplace(scene.output.directory / "protocol.csv", std::vector<io::CsvColumn>{});
    });
  }
  if (talk) print_header(scene, time, output, ranks, two_fluid.initial_mass_change(), start_time);
  auto save_checkpoint = [&] {
    write_run_checkpoint(scene, two_fluid, clock, steps_before + clock.statistics().steps, steps, initial_height);
  };

  if (!checkpoint) {
    output.write_fields(model, 0.0, 0);
    for (std::size_t p = 0; p < probe_schedules.size(); ++p) output.write_probe(model, p, 0.0);
    output.write_monitors(model, 0.0, true);
  }
  const double setup_seconds = seconds_since(started);

  const Clock::time_point loop_started = Clock::now();
  const numerics::ProgressLine progress(time.end, start_time);
  double last_progress = -1.0;
  long linear_iterations = 0, clipped_fractions = 0;
  const long cells = scene.mesh.cell_count();
  while (!clock.finished()) {
    const double dt = clock.next_dt();
    const StepReport report = two_fluid.advance(dt);
    linear_iterations += static_cast<long>(report.linear_iterations);
    clipped_fractions += report.clipped_fractions;
    if (!report.converged) {
      if (clock.reject(report.failure_kind, report.outer_iterations, report.failure) == numerics::AfterFailure::give_up) {
        // The model restored the start of the step: the last good state.
        if (output.last_field_time() != clock.time()) output.write_fields(model, clock.time(), steps_before + clock.statistics().steps);
        const RunSummary summary = summarise(clock, two_fluid.grid(), cells, linear_iterations, clipped_fractions, start_time, setup_seconds,
                                             seconds_since(loop_started), output.field_outputs());
        throw RunGaveUp(clock.give_up_message(), summary);
      }
      if (talk)
        std::cout << "  step at t = " << formatted("%.5g", clock.time()) << " s with dt = " << formatted("%.2g", dt)
                  << " s failed after " << report.outer_iterations << " outer iterations (" << report.failure
                  << "); retrying with dt = " << formatted("%.2g", clock.next_dt()) << " s" << std::endl;
      continue;
    }
    clock.accept(report.outer_iterations);
    const long step = steps_before + clock.statistics().steps;
    if (clock.output_due(field_schedule)) output.write_fields(model, clock.time(), step);
    for (std::size_t p = 0; p < probe_schedules.size(); ++p)
      if (clock.output_due(probe_schedules[p])) output.write_probe(model, p, clock.time());
    output.write_monitors(model, clock.time());
    if (steps) {
      const BedState bed = bed_state(model, local_fractions, scene, scene.protocol.patch_index);
      const protocol::Observation seen{clock.time(), bed.fastest_speed, bed.discharge, bed.height / initial_height - 1.0};
      const protocol::Decision decision = steps->observe(seen);
      if (decision != protocol::Decision::hold) {
        const protocol::StepRecord& record = steps->last_record();
        const double gradient = protocol::hydraulic_gradient(record.pressure, scene.fluid.density,
                                                             std::abs(scene.domain.gravity[static_cast<std::size_t>(vertical)]), initial_height);
        io::on_rank_zero(comm, [&] { protocol_writer->write(record, gradient, bed.porosity, {}); });
        if (talk) std::cout << "  protocol: " << steps->describe_last() << std::endl;
        if (decision == protocol::Decision::finished) break;
        two_fluid.set_patch_pressure(scene.protocol.patch_index, steps->pressure());
      }
    }
    // After the step's outputs and the protocol's decision: a restart continues with the next step.
    if (clock.output_due(checkpoint_schedule) && !clock.finished()) save_checkpoint();
    if (talk) {
      // One line a step, but not more than one a second.
      const double wall = seconds_since(loop_started);
      if (last_progress < 0.0 || wall - last_progress >= 1.0 || clock.finished()) {
        last_progress = wall;
        std::cout << progress.format(clock.time(), dt, report.outer_iterations, wall);
        if (clock.statistics().retries > 0) std::cout << "  (" << clock.statistics().retries << " retried)";
        std::cout << std::endl;
      }
    }
  }
  // An end between two output times (--end) still leaves its state on disk, and a checkpoint
  // there lets the run be continued to a later end.
  if (output.last_field_time() != clock.time()) output.write_fields(model, clock.time(), steps_before + clock.statistics().steps);
  save_checkpoint();
  RunSummary summary = summarise(clock, two_fluid.grid(), cells, linear_iterations, clipped_fractions, start_time, setup_seconds,
                                 seconds_since(loop_started), output.field_outputs());
  if (steps) summary.protocol = steps->outcome();
  return summary;
}

}  // namespace quicksand::tfm
