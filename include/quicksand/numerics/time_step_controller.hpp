#pragma once
// The time step of an implicit two-fluid run (tfm-numerics.md section 5): which dt the time loop
// tries next, what it does after a step converged or failed, and when it lands on the end and
// on output times.
//
// The loop, with the state of t_n kept for a retry:
//
//   TimeStepController clock(scene.time, scene.numerics.max_outer_iterations);
//   const auto fields = clock.add_output_schedule(scene.output.fields_every);
//   while (!clock.finished()) {
//     const double dt = clock.next_dt();
//     const StepResult result = advance(dt);                 // the outer iterations
//     if (result.converged) {
//       clock.accept(result.outer_iterations);
//       if (clock.output_due(fields)) write_fields(clock.time());
//     } else {
//       restore_start_of_step_state();
//       if (clock.reject(result.failure, result.outer_iterations) == AfterFailure::give_up) {
//         write_fields(clock.time());                       // the last good state
//         stop_run(clock.give_up_message());
//       }
//     }
//   }
//
// Rules (the scene's [time] table gives end, dt, dt_min, dt_max, adaptive):
// * The step size starts at the scene's dt.
// * Growth: after an accepted step of the full step size that converged in at most
//   growth_iteration_limit() outer iterations (a third of max_outer by default: 16 of 50), the
//   step size grows by 1/0.9, up to dt_max. A step that needed more iterations keeps its size.
// * Failure (the outer loop did not converge within max_outer, a volume fraction left its bounds,
//   or a residual grew tenfold): the caller restores the start-of-step state and the next try
//   uses half the failed step. When that half would be below dt_min, the controller gives up.
// * adaptive = false: the step size never changes, and the first failure gives up.
// * Landing: a step never passes the end time or a registered output time t = k * every
//   (k = 1, 2, ...); the step that reaches one ends on it exactly. When the distance left is
//   between one and two step sizes it is split into two equal steps, so no sliver of a step is
//   left before the target. A landing step is shorter than the step size only for itself: the
//   step after it uses the step size again (and it does not count towards growth).
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "quicksand/scene/scene.hpp"

namespace quicksand::numerics {

// Why a step failed; the caller has restored the start-of-step state.
enum class StepFailure {
  outer_not_converged,     // the outer loop did not reach the tolerance within max_outer iterations
  fraction_out_of_bounds,  // a volume fraction left [0, eps_s,max] (or clipping was needed)
  residual_grew,           // a normalised residual grew tenfold over the outer iterations
};
std::string_view to_string(StepFailure);

enum class AfterFailure { retry, give_up };

// The adjustable parts of the rules above.
struct TimeStepPolicy {
  // A step converged in at most this fraction of max_outer iterations lets dt grow.
  double growth_iteration_fraction = 1.0 / 3.0;
  double growth_factor = 1.0 / 0.9;  // dt multiplier after such a step
  double cut_factor = 0.5;           // dt multiplier after a failed step
};

// Counters for the benchmark line; dt are the accepted steps' sizes [s].
struct TimeStepStatistics {
  long steps = 0;                      // accepted steps
  long retries = 0;                    // failed tries followed by another try
  long outer_iterations = 0;           // all outer iterations spent, failed tries included
  long outer_iterations_rejected = 0;  // of those, the ones spent on failed tries
  double total_dt = 0;                 // simulated time advanced [s]
  double min_dt = 0;                   // [s]; 0 before the first step
  double max_dt = 0;                   // [s]
  double mean_dt() const { return steps > 0 ? total_dt / static_cast<double>(steps) : 0.0; }
  // The cost of an accepted step, its failed tries included.
  double outer_iterations_per_step() const {
    return steps > 0 ? static_cast<double>(outer_iterations) / static_cast<double>(steps) : 0.0;
  }
  // "412 steps (37 retried), dt mean 1.2e-4 s min 3.1e-5 s max 2.0e-4 s, 7.3 outer iterations per step"
  std::string summary() const;
};

class TimeStepController {
 public:
  // `start_time` is where the run begins (a restart's time); the run ends at time.end.
  // Throws std::invalid_argument unless 0 < dt_min <= dt <= dt_max, start_time < end and
  // max_outer_iterations >= 1 (the scene parser guarantees these for a scene), or for a policy
  // outside 0 <= fraction <= 1, growth >= 1, 0 < cut < 1.
  TimeStepController(const scene::TimeControl& time, int max_outer_iterations, double start_time = 0.0,
                     TimeStepPolicy policy = {});

  // Where the clock stands between steps, for a checkpoint: the time, the compensation of its
  // summation and the step size. resume() continues from one; call it before any output
  // schedule is added. Throws std::invalid_argument unless time < end and dt_min <= dt <= dt_max.
  struct Position {
    double time, time_carry, dt;
  };
  Position position() const { return {time_, time_carry_, dt_}; }
  void resume(const Position& position);

  // Outputs at t = k * every for every k with k * every after the start time; returns the
  // schedule's index for output_due. Throws std::invalid_argument unless every > 0.
  std::size_t add_output_schedule(double every);

  // The dt to try for the step from time(): the step size, shortened to land on the next target.
  // Not after finished() or a give-up.
  double next_dt() const;

  // The step of next_dt() converged in `outer_iterations`: time() advances by it.
  void accept(int outer_iterations);
  // The step of next_dt() failed after `outer_iterations`; time() stays. `detail` (where, which
  // field) goes into the give-up message.
  AfterFailure reject(StepFailure reason, int outer_iterations, std::string detail = {});

  double time() const { return time_; }        // the last accepted time [s]
  double step_size() const { return dt_; }     // the step size, before any landing shortening [s]
  bool finished() const;                       // time() has reached the end
  bool gave_up() const { return gave_up_; }
  // The last accepted step landed on one of this schedule's times.
  bool output_due(std::size_t schedule) const;
  // The earliest registered output time after time() [s]; +infinity with none registered.
  double next_output_time() const;
  int last_outer_iterations() const { return last_outer_iterations_; }
  int growth_iteration_limit() const { return growth_iteration_limit_; }

  // After a give-up: one sentence naming the time, the failed dt, the reason and dt_min (or the
  // fixed step), and saying the last good state is written: the caller writes the state at time()
  // before it prints this.
  std::string give_up_message() const;

  const TimeStepStatistics& statistics() const { return statistics_; }

 private:
  struct Plan {
    double dt;
    bool lands;      // ends exactly on `target`
    bool shortened;  // shorter than the step size
    double target;
  };
  struct Schedule {
    double every;
    long next;  // index k of the next output time k * every
    bool due = false;
  };
  Plan plan() const;
  double nearest_target() const;
  double slack(double t) const;
  void advance_schedules();

  scene::TimeControl time_control_;
  int max_outer_iterations_;
  TimeStepPolicy policy_;
  int growth_iteration_limit_;
  double time_;
  double time_carry_ = 0;  // Kahan compensation: many steps between landings add no drift
  double dt_;
  std::vector<Schedule> schedules_;
  int last_outer_iterations_ = 0;
  TimeStepStatistics statistics_;

  bool gave_up_ = false;
  StepFailure failure_reason_ = StepFailure::outer_not_converged;
  std::string failure_detail_;
  double failed_dt_ = 0;
  int failed_outer_iterations_ = 0;
};

// One terminal line of progress:
//   t = 0.1234 s / 3 s (4.1%)  dt = 1.2e-4 s  outer 7  ETA 3m12s
// t is printed to 1e-4 of the end time's order of magnitude (4 decimals for an end of 1..10 s);
// the ETA extrapolates the wall time per simulated second since the start ("ETA --" before any
// progress).
class ProgressLine {
 public:
  explicit ProgressLine(double end_time, double start_time = 0.0);
  std::string format(double time, double dt, int outer_iterations, double wall_seconds) const;

 private:
  double end_;
  double start_;
  int time_decimals_;
};

// 45 -> "45s", 192 -> "3m12s", 7380 -> "2h03m", 183600 -> "2d03h"; rounded to the second.
std::string format_duration(double seconds);

}  // namespace quicksand::numerics
