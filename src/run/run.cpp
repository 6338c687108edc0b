#include "quicksand/run/run.hpp"

#include <chrono>
#include <cmath>
#include <iostream>
#include <vector>

#include "quicksand/errors.hpp"
#include "quicksand/format.hpp"
#include "quicksand/numerics/time_step_controller.hpp"
#include "quicksand/protocol/pressure_protocol.hpp"

namespace quicksand::run {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

}  // namespace

std::string run_scene(const scene::Scene& scene, const RunOptions& options, const std::string& engine_name, const EngineFactory& make) {
  const Clock::time_point started = Clock::now();
  MPI_Comm comm = PETSC_COMM_WORLD;
  int rank = 0;
  QS_CHECK(MPI_Comm_rank(comm, &rank));
  const bool talk = rank == 0 && !options.quiet;

  Start start;
  start.time = scene.time;
  if (options.end_time) {
    const double end = *options.end_time;
    if (!std::isfinite(end) || end <= 0.0)
      throw InputError({"command line"}, "--end", formatted("%g", end), "the run starts at t = 0", "a time > 0 (s)");
    start.time.end = end;
  }
  start.talk = talk;
  const io::OutputDirectoryLock output_lock = io::prepare_output_directory(scene, options, comm);
  if (options.restart) start.checkpoint = io::read_run_checkpoint(scene, engine_name, start.time.end, comm);
  const std::unique_ptr<Engine> made = make(start);
  Engine& engine = *made;
  const std::optional<io::CheckpointRecord>& checkpoint = start.checkpoint;

  std::optional<io::OutputRestart> output_restart;
  if (checkpoint) output_restart = io::OutputRestart{checkpoint->number("time"), static_cast<long>(checkpoint->number("step"))};
  const double start_time = output_restart ? output_restart->time : 0.0;
  // The accepted steps of the whole run name the field outputs: a restart counts on.
  long step = output_restart ? output_restart->step : 0;
  io::RunOutput output(engine.fields(), scene, output_restart);
  const std::size_t field_schedule = engine.add_output_schedule(scene.output.fields_every);
  const std::size_t checkpoint_schedule = engine.add_output_schedule(scene.output.checkpoint_every);
  std::vector<std::size_t> probe_schedules;
  for (const auto& probe : scene.output.probes) probe_schedules.push_back(engine.add_output_schedule(probe.every));

  // The heave's reference is the bed at t = 0: a checkpoint keeps it.
  const double initial_height = checkpoint ? checkpoint->number("initial_height") : engine.bed().height;
  std::optional<protocol::PressureProtocol> steps;
  std::optional<protocol::ProtocolWriter> protocol_writer;
  const int vertical = scene.domain.dimension - 1;
  if (scene.protocol.enabled) {
    steps.emplace(scene.protocol, 0.0);
    if (checkpoint) steps->restore(*checkpoint);
    if (!(initial_height > 0.0))
      throw InputError({scene.file.string()}, "protocol", "", "the protocol watches a bed, and the initial regions hold no solids",
                       "an [[initial.regions]] entry with solids");
    engine.set_patch_pressure(scene.protocol.patch_index, steps->pressure());
    io::on_rank_zero(comm, [&] {
      if (checkpoint)
        protocol_writer.emplace(scene.output.directory / "protocol.csv", engine.protocol_columns(), steps->step());
      else
        protocol_writer.emplace(scene.output.directory / "protocol.csv", engine.protocol_columns());
    });
  }
  if (talk) engine.print_header(output, start_time);

  auto write_state = [&](double t) {
    output.write_fields(engine.fields(), t, step);
    engine.write_state(t, step);
  };
  auto save_checkpoint = [&] {
    io::CheckpointRecord record = io::run_checkpoint_record(scene, engine_name, engine.time());
    record.set("step", static_cast<double>(step));
    record.set("initial_height", initial_height);
    if (steps) steps->save(record);
    engine.save(record);
    io::write_checkpoint(io::checkpoint_path(scene.output.directory), comm, record, engine.checkpoint_vectors());
  };
  if (!checkpoint) {
    write_state(0.0);
    for (std::size_t p = 0; p < probe_schedules.size(); ++p) output.write_probe(engine.fields(), p, 0.0);
    output.write_monitors(engine.fields(), 0.0, true);
    engine.write_monitors(true, initial_height);
  }
  const double setup_seconds = seconds_since(started);

  const Clock::time_point loop_started = Clock::now();
  auto times = [&] {
    return RunTimes{start_time, engine.time(), setup_seconds, seconds_since(loop_started), output.field_outputs(),
                    steps ? steps->outcome() : std::string()};
  };
  const numerics::ProgressLine progress(start.time.end, start_time);
  double last_progress = -1.0;
  const bool ramped = steps && scene.protocol.kind == scene::ProtocolKind::ramped_pressure;
  while (!engine.finished()) {
    // A ramp's pressure follows the clock: each step takes the pressure of its start.
    if (ramped) engine.set_patch_pressure(scene.protocol.patch_index, steps->pressure_at(engine.time()));
    const StepTaken taken = engine.step();
    if (taken.gave_up) {
      // The engine is back at the start of the step that failed: the last good state.
      if (output.last_field_time() != engine.time()) write_state(engine.time());
      throw RunGaveUp(taken.give_up_message, engine.summary(times()));
    }
    ++step;
    const double t = engine.time();
    if (engine.output_due(field_schedule)) write_state(t);
    for (std::size_t p = 0; p < probe_schedules.size(); ++p)
      if (engine.output_due(probe_schedules[p])) output.write_probe(engine.fields(), p, t);
    output.write_monitors(engine.fields(), t);
    engine.write_monitors(false, initial_height);
    if (steps) {
      const BedReading bed = engine.bed();
      const protocol::Decision decision = steps->observe({t, bed.fastest_speed, bed.discharge, bed.height / initial_height - 1.0});
      if (decision != protocol::Decision::hold) {
        const protocol::StepRecord& record = steps->last_record();
        const double gradient = protocol::hydraulic_gradient(record.pressure, scene.fluid.density,
                                                             std::abs(scene.domain.gravity[static_cast<std::size_t>(vertical)]), initial_height);
        const std::vector<double> extra = engine.protocol_values();
        io::on_rank_zero(comm, [&] { protocol_writer->write(record, gradient, bed.porosity, extra); });
        if (talk) std::cout << "  protocol: " << steps->describe_last() << std::endl;
        if (decision == protocol::Decision::finished) break;
        engine.set_patch_pressure(scene.protocol.patch_index, steps->pressure());
      }
    }
    // After the step's outputs and the protocol's decision: a restart continues with the next step.
    if (engine.output_due(checkpoint_schedule) && !engine.finished()) save_checkpoint();
    if (talk) {
      // One line a step, but not more than one a second.
      const double wall = seconds_since(loop_started);
      if (last_progress < 0.0 || wall - last_progress >= 1.0 || engine.finished()) {
        last_progress = wall;
        std::cout << progress.format(t, taken.dt, taken.outer_iterations, wall) << engine.progress_suffix() << std::endl;
      }
    }
  }
  // An end between two output times (--end) still leaves its state on disk, and a checkpoint
  // there lets the run be continued to a later end.
  if (output.last_field_time() != engine.time()) write_state(engine.time());
  save_checkpoint();
  return engine.summary(times());
}

}  // namespace quicksand::run
