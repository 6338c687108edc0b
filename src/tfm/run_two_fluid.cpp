#include "quicksand/tfm/run_two_fluid.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <regex>
#include <system_error>

#include "quicksand/errors.hpp"
#include "run_output.hpp"

namespace quicksand::tfm {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

std::string number(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// Refuses (on every rank alike) an output directory that holds an earlier run's .xmf, unless
// `overwrite`; then removes that run's field series, which a shorter new run would not replace.
// Collective; decided on rank 0, which is the one that writes.
void prepare_output_directory(const scene::Scene& scene, bool overwrite, MPI_Comm comm, int rank) {
  namespace fs = std::filesystem;
  const fs::path& directory = scene.output.directory;
  // 0: fine; 1: holds an earlier run's .xmf; 2: not a directory; 3: cannot be cleaned.
  int verdict = 0;
  std::string detail;
  if (rank == 0) {
    std::error_code error;
    if (fs::exists(directory, error) && !fs::is_directory(directory, error)) {
      verdict = 2;
    } else if (fs::is_directory(directory, error)) {
      std::vector<fs::path> xmf;
      for (const auto& entry : fs::directory_iterator(directory, error))
        if (entry.path().extension() == ".xmf") xmf.push_back(entry.path());
      if (!xmf.empty() && !overwrite) {
        verdict = 1;
        detail = xmf.front().filename().string();
      } else if (overwrite) {
        static const std::regex series(R"(fields(\.xmf|_[0-9]{6,}\.h5(\.part)?))");
        for (const auto& entry : fs::directory_iterator(directory, error))
          if (std::regex_match(entry.path().filename().string(), series) && !fs::remove(entry.path(), error)) {
            verdict = 3;
            detail = entry.path().string() + ": " + error.message();
          }
      }
    }
  }
  QS_CHECK(MPI_Bcast(&verdict, 1, MPI_INT, 0, comm));
  if (verdict == 0) return;
  int length = static_cast<int>(detail.size());
  QS_CHECK(MPI_Bcast(&length, 1, MPI_INT, 0, comm));
  detail.resize(static_cast<std::size_t>(length));
  QS_CHECK(MPI_Bcast(detail.data(), length, MPI_CHAR, 0, comm));
  const std::string value = "\"" + directory.string() + "\"";
  if (verdict == 1)
    throw InputError({scene.file.string()}, "output.directory", value,
                     "holds the outputs of an earlier run (" + detail + "); refusing to write over them",
                     "a new directory, one without .xmf files, or `quicksand run --overwrite` to replace them");
  if (verdict == 2)
    throw InputError({scene.file.string()}, "output.directory", value, "exists and is not a directory", "a directory");
  throw InputError({scene.file.string()}, "output.directory", value,
                   "cannot remove the earlier run's outputs (" + detail + ")", "a directory this user may write");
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

void print_header(const scene::Scene& scene, const scene::TimeControl& time, const RunOutput& output, int ranks) {
  std::string mesh;
  for (int a = 0; a < scene.domain.dimension; ++a) mesh += (a ? " x " : "") + std::to_string(scene.mesh.axes[a].cells());
  std::cout << "quicksand run: " << (scene.title.empty() ? scene.file.string() : scene.title) << "\n"
            << "  two-fluid model, " << scene.domain.dimension << "D, " << scene.mesh.cell_count() << " cells (" << mesh << "), "
            << scene.solids.size() << " solid phase" << (scene.solids.size() == 1 ? "" : "s") << ", " << ranks << " rank"
            << (ranks == 1 ? "" : "s") << "\n"
            << "  t = 0 -> " << time.end << " s, dt = " << time.dt << " s"
            << (time.adaptive ? " (adaptive, " + number("%g", time.dt_min) + " .. " + number("%g", time.dt_max) + " s)"
                              : " (fixed)")
            << "\n  output: " << scene.output.directory.string() << ", fields every " << scene.output.fields_every << " s:";
  for (const auto& q : output.field_quantities()) std::cout << " " << q.name;
  std::cout << "; " << scene.output.probes.size() << " probe" << (scene.output.probes.size() == 1 ? "" : "s") << ", "
            << scene.output.monitors.size() << " monitor" << (scene.output.monitors.size() == 1 ? "" : "s") << "\n";
  std::cout << std::flush;
}

}  // namespace

std::string RunSummary::text() const {
  return std::to_string(cells) + " cells, " + std::to_string(steps) + " steps (" + std::to_string(retries) + " retried), " +
         number("%.1f", outer_iterations_per_step) + " outer and " + number("%.1f", linear_iterations_per_step) +
         " linear iterations per step, " + std::to_string(clipped_fractions) + " solids fractions clipped at zero, dt mean " + number("%.2g", mean_dt) + " s (" + number("%.2g", min_dt) + " .. " +
         number("%.2g", max_dt) + " s), t = " + number("%g", start_time) + " -> " + number("%g", end_time) + " s, wall " +
         number("%.3g", wall_seconds) + " s (set-up " + number("%.2g", setup_seconds) + " s), " +
         number("%.3g", microseconds_per_cell_step) + " us per cell per step, " + number("%.3g", wall_per_simulated_second) +
         " wall s per simulated s, " + std::to_string(ranks) + (ranks == 1 ? " rank" : " ranks");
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
      throw InputError({"command line"}, "--end", number("%g", end), "the run starts at t = 0", "a time > 0 (s)");
    time.end = end;
  }
  prepare_output_directory(scene, options.overwrite, comm, rank);

  TwoFluidModel model(comm, scene);
  RunOutput output(model, scene);
  // Grow the step after any step that converged in half the allowed outer iterations: on the
  // benchmark jet this lets dt reach dt_max (mean 7.8e-4 s against 2.3e-4 s with a third) for
  // 19.5 instead of 16.5 iterations a step, a third of the wall time per simulated second.
  numerics::TimeStepPolicy policy;
  policy.growth_iteration_fraction = 0.5;
  numerics::TimeStepController clock(time, scene.numerics.max_outer_iterations, 0.0, policy);
  const std::size_t field_schedule = clock.add_output_schedule(scene.output.fields_every);
  std::vector<std::size_t> probe_schedules;
  for (const auto& probe : scene.output.probes) probe_schedules.push_back(clock.add_output_schedule(probe.every));
  if (talk) print_header(scene, time, output, ranks);

  output.write_fields(model, 0.0, 0);
  for (std::size_t p = 0; p < probe_schedules.size(); ++p) output.write_probe(model, p, 0.0);
  output.write_monitors(model, 0.0, true);
  const double setup_seconds = seconds_since(started);

  const Clock::time_point loop_started = Clock::now();
  const numerics::ProgressLine progress(time.end);
  double last_progress = -1.0;
  long linear_iterations = 0, clipped_fractions = 0;
  const long cells = scene.mesh.cell_count();
  while (!clock.finished()) {
    const double dt = clock.next_dt();
    const StepReport report = model.advance(dt);
    linear_iterations += static_cast<long>(report.linear_iterations);
    clipped_fractions += report.clipped_fractions;
    if (!report.converged) {
      if (clock.reject(report.failure_kind, report.outer_iterations, report.failure) == numerics::AfterFailure::give_up) {
        // The model restored the start of the step: the last good state.
        if (output.last_field_time() != clock.time()) output.write_fields(model, clock.time(), clock.statistics().steps);
        const RunSummary summary = summarise(clock, model.grid(), cells, linear_iterations, clipped_fractions, 0.0, setup_seconds,
                                             seconds_since(loop_started), output.field_outputs());
        throw RunGaveUp(clock.give_up_message(), summary);
      }
      if (talk)
        std::cout << "  step at t = " << number("%.5g", clock.time()) << " s with dt = " << number("%.2g", dt)
                  << " s failed after " << report.outer_iterations << " outer iterations (" << report.failure
                  << "); retrying with dt = " << number("%.2g", clock.next_dt()) << " s" << std::endl;
      continue;
    }
    clock.accept(report.outer_iterations);
    const long step = clock.statistics().steps;
    if (clock.output_due(field_schedule)) output.write_fields(model, clock.time(), step);
    for (std::size_t p = 0; p < probe_schedules.size(); ++p)
      if (clock.output_due(probe_schedules[p])) output.write_probe(model, p, clock.time());
    output.write_monitors(model, clock.time());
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
  // An end between two output times (--end) still leaves its state on disk.
  if (output.last_field_time() != clock.time()) output.write_fields(model, clock.time(), clock.statistics().steps);
  return summarise(clock, model.grid(), cells, linear_iterations, clipped_fractions, 0.0, setup_seconds, seconds_since(loop_started),
                   output.field_outputs());
}

}  // namespace quicksand::tfm
