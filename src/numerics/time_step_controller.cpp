#include "quicksand/numerics/time_step_controller.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>

namespace quicksand::numerics {
namespace {

std::string printf_number(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

// "%.1e" without the exponent's padding: 1.2e-04 -> 1.2e-4, 3.0e+00 -> 3.0e0.
std::string short_exponent(double value) {
  std::string text = printf_number("%.1e", value);
  const auto e = text.find('e');
  if (e == std::string::npos) return text;  // inf, nan
  std::string mantissa = text.substr(0, e);
  std::string exponent = text.substr(e + 1);
  std::string sign;
  if (!exponent.empty() && (exponent[0] == '-' || exponent[0] == '+')) {
    if (exponent[0] == '-') sign = "-";
    exponent.erase(0, 1);
  }
  const auto first_digit = exponent.find_first_not_of('0');
  exponent = first_digit == std::string::npos ? "0" : exponent.substr(first_digit);
  return mantissa + "e" + sign + exponent;
}

std::string seconds_text(double t) { return printf_number("%.9g", t) + " s"; }
std::string dt_text(double dt) { return printf_number("%.3g", dt) + " s"; }

}  // namespace

std::string_view to_string(StepFailure reason) {
  switch (reason) {
    case StepFailure::outer_not_converged: return "the outer loop did not converge";
    case StepFailure::fraction_out_of_bounds: return "a volume fraction went out of bounds";
    case StepFailure::residual_grew: return "a residual grew tenfold";
  }
  return "unknown failure";
}

std::string TimeStepStatistics::summary() const {
  return std::to_string(steps) + " steps (" + std::to_string(retries) + " retried), dt mean " +
         short_exponent(mean_dt()) + " s min " + short_exponent(min_dt) + " s max " + short_exponent(max_dt) +
         " s, " + printf_number("%.1f", outer_iterations_per_step()) + " outer iterations per step";
}

TimeStepController::TimeStepController(const scene::TimeControl& time, int max_outer_iterations, double start_time,
                                       TimeStepPolicy policy)
    : time_control_(time),
      max_outer_iterations_(max_outer_iterations),
      policy_(policy),
      time_(start_time),
      dt_(time.dt) {
  if (!(time.dt_min > 0.0 && time.dt_min <= time.dt && time.dt <= time.dt_max))
    throw std::invalid_argument("time step: need 0 < dt_min <= dt <= dt_max, got dt_min = " + dt_text(time.dt_min) +
                                ", dt = " + dt_text(time.dt) + ", dt_max = " + dt_text(time.dt_max));
  if (!(start_time < time.end))
    throw std::invalid_argument("time step: the start time " + seconds_text(start_time) +
                                " is not before the end " + seconds_text(time.end));
  if (max_outer_iterations < 1)
    throw std::invalid_argument("time step: max_outer_iterations = " + std::to_string(max_outer_iterations) +
                                " is below 1");
  if (!(policy.growth_iteration_fraction >= 0.0 && policy.growth_iteration_fraction <= 1.0 &&
        policy.growth_factor >= 1.0 && policy.cut_factor > 0.0 && policy.cut_factor < 1.0))
    throw std::invalid_argument("time step: the policy needs 0 <= growth_iteration_fraction <= 1, "
                                "growth_factor >= 1 and 0 < cut_factor < 1");
  // The iteration count is an integer, the fraction of max_outer usually not (50 / 3 = 16.7):
  // at most floor(fraction max_outer) iterations let dt grow. The 1e-12 keeps a product that is
  // an integer in exact arithmetic (1/3 of 30) from rounding below it.
  growth_iteration_limit_ =
      static_cast<int>(std::floor(policy.growth_iteration_fraction * max_outer_iterations * (1.0 + 1e-12)));
}

void TimeStepController::resume(const Position& position) {
  if (!schedules_.empty()) throw std::logic_error("time step: resume() after an output schedule was added");
  if (!(position.time < time_control_.end))
    throw std::invalid_argument("time step: the time to resume from, " + seconds_text(position.time) + ", is not before the end " +
                                seconds_text(time_control_.end));
  if (!(position.dt >= time_control_.dt_min && position.dt <= time_control_.dt_max))
    throw std::invalid_argument("time step: the step size to resume with, " + dt_text(position.dt) + ", is outside dt_min = " +
                                dt_text(time_control_.dt_min) + " .. dt_max = " + dt_text(time_control_.dt_max));
  time_ = position.time;
  time_carry_ = position.time_carry;
  dt_ = position.dt;
}

// Two times closer than this are the same instant. Relative to dt_min it is far below any step
// the run takes; the second term covers the rounding of t itself when dt_min is tiny against t.
double TimeStepController::slack(double t) const {
  return 1e-6 * time_control_.dt_min + 4.0 * std::numeric_limits<double>::epsilon() * std::abs(t);
}

std::size_t TimeStepController::add_output_schedule(double every) {
  if (!(every > 0.0 && std::isfinite(every)))
    throw std::invalid_argument("time step: an output interval must be positive, got " + dt_text(every));
  // The first output time k * every after the start; an output at the start itself is the caller's.
  const double limit = time_ + slack(time_);
  auto k = static_cast<long>(std::floor(time_ / every)) + 1;
  while (k > 1 && static_cast<double>(k - 1) * every > limit) --k;
  while (static_cast<double>(k) * every <= limit) ++k;
  schedules_.push_back({every, k});
  return schedules_.size() - 1;
}

double TimeStepController::nearest_target() const {
  double target = time_control_.end;
  // k * every by multiplication, not by summing every: the output times carry no drift.
  for (const Schedule& s : schedules_) target = std::min(target, static_cast<double>(s.next) * s.every);
  return target;
}

double TimeStepController::next_output_time() const {
  double next = std::numeric_limits<double>::infinity();
  for (const Schedule& s : schedules_) next = std::min(next, static_cast<double>(s.next) * s.every);
  return next;
}

bool TimeStepController::finished() const { return time_ >= time_control_.end - slack(time_control_.end); }

bool TimeStepController::output_due(std::size_t schedule) const {
  assert(schedule < schedules_.size());
  return schedules_[schedule].due;
}

TimeStepController::Plan TimeStepController::plan() const {
  const double target = nearest_target();
  const double remaining = target - time_;
  const double s = slack(target);
  // Within one step (give or take the slack that rounding of t needs): end this step on the target.
  if (remaining <= dt_ + s) return {remaining, true, remaining < dt_ - s, target};
  // Between one and two steps: two equal steps, rather than a full one and a sliver.
  if (remaining < 2.0 * dt_) return {0.5 * remaining, false, true, target};
  return {dt_, false, false, target};
}

double TimeStepController::next_dt() const {
  assert(!finished() && !gave_up_);
  return plan().dt;
}

void TimeStepController::advance_schedules() {
  const double limit = time_ + slack(time_);
  for (Schedule& s : schedules_) {
    s.due = false;
    // Several schedules can share an instant (fields every 0.1 s, a probe every 0.01 s).
    while (static_cast<double>(s.next) * s.every <= limit) {
      s.due = true;
      ++s.next;
    }
  }
}

void TimeStepController::accept(int outer_iterations) {
  assert(!finished() && !gave_up_);
  const Plan step = plan();

  TimeStepStatistics& st = statistics_;
  st.min_dt = st.steps == 0 ? step.dt : std::min(st.min_dt, step.dt);
  st.max_dt = std::max(st.max_dt, step.dt);
  ++st.steps;
  st.total_dt += step.dt;
  st.outer_iterations += outer_iterations;
  last_outer_iterations_ = outer_iterations;

  if (step.lands) {
    // Exactly on the target, so outputs happen at k * every and the run ends at `end`.
    time_ = step.target;
    time_carry_ = 0.0;
  } else {
    // Kahan summation t += dt: thousands of fixed steps between outputs still meet the next one
    // to rounding instead of drifting by one rounding error per step.
    const double increment = step.dt - time_carry_;
    const double sum = time_ + increment;
    time_carry_ = (sum - time_) - increment;
    time_ = sum;
  }
  advance_schedules();

  // A step shortened to land says little about the full step size, so only a full step can grow it.
  if (time_control_.adaptive && !step.shortened && outer_iterations <= growth_iteration_limit_)
    // dt <- min(dt / 0.9, dt_max)
    dt_ = std::min(dt_ * policy_.growth_factor, time_control_.dt_max);
}

AfterFailure TimeStepController::reject(StepFailure reason, int outer_iterations, std::string detail) {
  assert(!finished() && !gave_up_);
  const Plan step = plan();
  statistics_.outer_iterations += outer_iterations;
  statistics_.outer_iterations_rejected += outer_iterations;
  last_outer_iterations_ = outer_iterations;

  failure_reason_ = reason;
  failure_detail_ = std::move(detail);
  failed_dt_ = step.dt;
  failed_outer_iterations_ = outer_iterations;

  // A fixed step has nothing to fall back on.
  if (!time_control_.adaptive) {
    gave_up_ = true;
    return AfterFailure::give_up;
  }
  // Retry from the same start with dt <- 0.5 dt (of the step that failed, landing or not).
  const double cut = step.dt * policy_.cut_factor;
  if (cut < time_control_.dt_min) {
    gave_up_ = true;
    return AfterFailure::give_up;
  }
  dt_ = cut;
  ++statistics_.retries;
  return AfterFailure::retry;
}

std::string TimeStepController::give_up_message() const {
  if (!gave_up_) return {};
  std::string why(to_string(failure_reason_));
  if (failure_reason_ == StepFailure::outer_not_converged)
    why += " within " + std::to_string(max_outer_iterations_) + " iterations";
  else
    why += " after " + std::to_string(failed_outer_iterations_) + " outer iterations";
  if (!failure_detail_.empty()) why += ": " + failure_detail_;

  std::string text = "stopped at t = " + seconds_text(time_) + ": the step with dt = " + dt_text(failed_dt_) +
                     " failed (" + why + ")";
  if (!time_control_.adaptive)
    text += ", and the time step is fixed ([time] adaptive = false; set it to true to let dt shrink)";
  else
    text += ", and the next try, dt = " + dt_text(failed_dt_ * policy_.cut_factor) + ", would be below dt_min = " +
            dt_text(time_control_.dt_min);
  return text + "; the last good state, t = " + seconds_text(time_) + ", is written";
}

ProgressLine::ProgressLine(double end_time, double start_time) : end_(end_time), start_(start_time) {
  // 1e-4 of the end's order of magnitude: 4 decimals for an end of 1..10 s, 6 for 0.01..0.1 s.
  const double magnitude = end_time > 0.0 ? std::floor(std::log10(end_time)) : 0.0;
  time_decimals_ = static_cast<int>(std::clamp(4.0 - magnitude, 0.0, 15.0));
}

std::string ProgressLine::format(double time, double dt, int outer_iterations, double wall_seconds) const {
  char t_text[64];
  std::snprintf(t_text, sizeof t_text, "%.*f", time_decimals_, time);
  const double percent = end_ > 0.0 ? 100.0 * time / end_ : 0.0;

  std::string eta = "--";
  const double progressed = time - start_;
  if (time >= end_) {
    eta = format_duration(0.0);
  } else if (progressed > 0.0 && wall_seconds > 0.0) {
    // The wall time still needed at the rate so far: wall * (end - t) / (t - t_start).
    eta = format_duration(wall_seconds * (end_ - time) / progressed);
  }
  return "t = " + std::string(t_text) + " s / " + printf_number("%g", end_) + " s (" +
         printf_number("%.1f", percent) + "%)  dt = " + short_exponent(dt) + " s  outer " +
         std::to_string(outer_iterations) + "  ETA " + eta;
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds)) return "--";
  const long long s = std::llround(std::max(0.0, seconds));
  char text[64];
  if (s < 60)
    std::snprintf(text, sizeof text, "%llds", s);
  else if (s < 3600)
    std::snprintf(text, sizeof text, "%lldm%02llds", s / 60, s % 60);
  else if (s < 86400)
    std::snprintf(text, sizeof text, "%lldh%02lldm", s / 3600, (s % 3600) / 60);
  else
    std::snprintf(text, sizeof text, "%lldd%02lldh", s / 86400, (s % 86400) / 3600);
  return text;
}

}  // namespace quicksand::numerics
