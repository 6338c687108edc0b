// The adaptive time step: growth after quick steps, halving after failures, giving up below
// dt_min (and at once at fixed dt) with its message, landing on the end and on output times
// without shrinking the step size, restarts, counters, and the progress line.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "quicksand/numerics/time_step_controller.hpp"

using namespace quicksand::numerics;
using quicksand::scene::TimeControl;
using Catch::Matchers::Contains;

namespace {

constexpr double eps = std::numeric_limits<double>::epsilon();

// The step sizes a run takes when every step converges in `outer` iterations.
std::vector<double> run_to_end(TimeStepController& clock, int outer = 20) {
  std::vector<double> dts;
  while (!clock.finished()) {
    dts.push_back(clock.next_dt());
    clock.accept(outer);
  }
  return dts;
}

}  // namespace

TEST_CASE("dt starts at the scene's value and grows by 1/0.9 after quick steps, up to dt_max", "[time-step]") {
  TimeStepController clock(TimeControl{1.0, 1e-3, 1e-6, 2e-3, true}, 50);
  // At most a third of max_outer: floor(50 / 3) = 16 iterations.
  REQUIRE(clock.growth_iteration_limit() == 16);
  CHECK(clock.next_dt() == 1e-3);

  clock.accept(17);  // one over the limit: the step size stays
  CHECK(clock.next_dt() == 1e-3);
  clock.accept(16);  // on the limit: it grows
  CHECK(clock.next_dt() == Approx(1e-3 / 0.9).epsilon(4 * eps));

  // Six more quick steps: 1e-3 / 0.9^n for n = 2..6 (1.88e-3 at n = 6), then the cap 2e-3
  // (1e-3 / 0.9^7 = 2.09e-3).
  for (int n = 2; n <= 6; ++n) {
    clock.accept(3);
    CHECK(clock.next_dt() == Approx(1e-3 / std::pow(0.9, n)).epsilon(16 * eps));
  }
  clock.accept(3);
  CHECK(clock.next_dt() == 2e-3);
  clock.accept(1);
  CHECK(clock.next_dt() == 2e-3);

  SECTION("the limit is floor(fraction max_outer), and a custom fraction is honoured") {
    const TimeControl t{1.0, 1e-3, 1e-6, 2e-3, true};
    CHECK(TimeStepController(t, 30).growth_iteration_limit() == 10);  // 1/3 of 30, not 9 from rounding
    CHECK(TimeStepController(t, 3).growth_iteration_limit() == 1);
    CHECK(TimeStepController(t, 1).growth_iteration_limit() == 0);  // never grows
    CHECK(TimeStepController(t, 50, 0.0, TimeStepPolicy{0.5}).growth_iteration_limit() == 25);
  }
}

TEST_CASE("a failed step is retried from the same time at half the dt, and below dt_min the run stops", "[time-step]") {
  TimeStepController clock(TimeControl{1.0, 1e-3, 1e-4, 1e-2, true}, 50);
  clock.accept(20);
  REQUIRE(clock.time() == 1e-3);

  // 1e-3 -> 5e-4 -> 2.5e-4 -> 1.25e-4 are tried; the next, 6.25e-5, would be below dt_min = 1e-4.
  CHECK(clock.reject(StepFailure::outer_not_converged, 50) == AfterFailure::retry);
  CHECK(clock.time() == 1e-3);
  CHECK(clock.next_dt() == 5e-4);
  CHECK(clock.reject(StepFailure::residual_grew, 4) == AfterFailure::retry);
  CHECK(clock.next_dt() == 2.5e-4);
  CHECK(clock.reject(StepFailure::fraction_out_of_bounds, 9) == AfterFailure::retry);
  CHECK(clock.next_dt() == 1.25e-4);
  CHECK_FALSE(clock.gave_up());
  CHECK(clock.reject(StepFailure::outer_not_converged, 50) == AfterFailure::give_up);
  CHECK(clock.gave_up());
  CHECK(clock.time() == 1e-3);
  CHECK(clock.give_up_message() ==
        "stopped at t = 0.001 s: the step with dt = 0.000125 s failed (the outer loop did not converge within 50 "
        "iterations), and the next try, dt = 6.25e-05 s, would be below dt_min = 0.0001 s; the last good state, "
        "t = 0.001 s, is written");

  const TimeStepStatistics& st = clock.statistics();
  CHECK(st.steps == 1);
  CHECK(st.retries == 3);  // the give-up is not a retry
  CHECK(st.outer_iterations == 20 + 50 + 4 + 9 + 50);
  CHECK(st.outer_iterations_rejected == 50 + 4 + 9 + 50);

  SECTION("after a retry the step size grows back from the cut value") {
    TimeStepController c(TimeControl{1.0, 1e-3, 1e-4, 1e-2, true}, 50);
    REQUIRE(c.reject(StepFailure::residual_grew, 3) == AfterFailure::retry);
    c.accept(2);
    CHECK(c.time() == 5e-4);
    CHECK(c.next_dt() == Approx(5e-4 / 0.9).epsilon(4 * eps));
  }
}

TEST_CASE("at fixed dt the step never grows and the first failure stops the run", "[time-step]") {
  TimeStepController clock(TimeControl{1.0, 1e-2, 1e-4, 1e-1, false}, 50);
  for (int i = 0; i < 5; ++i) clock.accept(1);
  CHECK(clock.next_dt() == 1e-2);
  CHECK(clock.reject(StepFailure::fraction_out_of_bounds, 7, "eps_s = 0.71 in cell (3, 14)") == AfterFailure::give_up);
  CHECK(clock.statistics().retries == 0);
  CHECK(clock.give_up_message() ==
        "stopped at t = 0.05 s: the step with dt = 0.01 s failed (a volume fraction went out of bounds after 7 "
        "outer iterations: eps_s = 0.71 in cell (3, 14)), and the time step is fixed ([time] adaptive = false; "
        "set it to true to let dt shrink); the last good state, t = 0.05 s, is written");
}

TEST_CASE("the run ends on `end` exactly, without a sliver of a step", "[time-step]") {
  SECTION("a commensurate fixed step: 1000 steps of 1e-3 end at 1") {
    TimeStepController clock(TimeControl{1.0, 1e-3, 1e-6, 1e-3, false}, 50);
    const auto dts = run_to_end(clock);
    CHECK(dts.size() == 1000);
    CHECK(clock.time() == 1.0);
    // Every step is the scene's dt to rounding: no short last step.
    CHECK(clock.statistics().min_dt == Approx(1e-3).epsilon(1e-9));
    CHECK(clock.statistics().max_dt == Approx(1e-3).epsilon(1e-9));
  }
  SECTION("0.3 s steps to 1 s: 0.3, 0.3, then the 0.4 s left in two equal steps") {
    TimeStepController clock(TimeControl{1.0, 0.3, 0.01, 0.3, false}, 50);
    const auto dts = run_to_end(clock);
    REQUIRE(dts.size() == 4);
    CHECK(dts[0] == 0.3);
    CHECK(dts[1] == 0.3);
    CHECK(dts[2] == Approx(0.2).epsilon(4 * eps));
    CHECK(dts[3] == Approx(0.2).epsilon(4 * eps));
    CHECK(clock.time() == 1.0);
    CHECK(clock.finished());
  }
  SECTION("adaptive growth is cut short by the end, not carried past it") {
    TimeStepController clock(TimeControl{0.01, 1e-3, 1e-6, 1.0, true}, 50);
    const auto dts = run_to_end(clock, 1);
    CHECK(clock.time() == 0.01);
    double sum = 0;
    for (double dt : dts) sum += dt;
    CHECK(sum == Approx(0.01).epsilon(1e-14));
  }
}

TEST_CASE("outputs land on k * every exactly and the step size resumes after them", "[time-step]") {
  SECTION("fixed dt 0.03 with fields every 0.1: 0.03, 0.03, 0.02, 0.02 per interval") {
    TimeStepController clock(TimeControl{0.5, 0.03, 1e-4, 0.03, false}, 50);
    const auto fields = clock.add_output_schedule(0.1);
    CHECK(clock.next_output_time() == 0.1);
    std::vector<double> output_times;
    int steps = 0;
    while (!clock.finished()) {
      const double dt = clock.next_dt();
      // Never past an output time, never past the end.
      CHECK(clock.time() + dt <= clock.next_output_time() * (1 + 4 * eps));
      clock.accept(10);
      ++steps;
      if (clock.output_due(fields)) {
        output_times.push_back(clock.time());
        // The step after an output is the full step size again.
        if (!clock.finished()) CHECK(clock.next_dt() == 0.03);
      }
    }
    REQUIRE(output_times.size() == 5);
    for (int k = 1; k <= 5; ++k) CHECK(output_times[static_cast<std::size_t>(k - 1)] == k * 0.1);
    CHECK(steps == 20);
    CHECK(clock.step_size() == 0.03);
  }
  SECTION("adaptive: a landing step neither shrinks nor grows the step size") {
    TimeStepController clock(TimeControl{1.0, 0.04, 1e-4, 1.0, true}, 50);
    const auto fields = clock.add_output_schedule(0.1);
    clock.accept(1);  // 0.04, grows to 0.04 / 0.9 = 0.0444
    const double grown = 0.04 / 0.9;
    CHECK(clock.step_size() == Approx(grown).epsilon(4 * eps));
    // 0.06 left to 0.1, between one and two steps: two of 0.03
    CHECK(clock.next_dt() == Approx(0.03).epsilon(8 * eps));
    clock.accept(1);
    CHECK(clock.step_size() == Approx(grown).epsilon(4 * eps));
    clock.accept(1);
    CHECK(clock.time() == 0.1);
    CHECK(clock.output_due(fields));
    CHECK(clock.step_size() == Approx(grown).epsilon(4 * eps));
    CHECK(clock.next_dt() == Approx(grown).epsilon(4 * eps));
    clock.accept(1);
    CHECK_FALSE(clock.output_due(fields));
    CHECK(clock.step_size() == Approx(grown / 0.9).epsilon(8 * eps));
  }
  SECTION("a failed landing step is retried at half of itself") {
    TimeStepController clock(TimeControl{1.0, 0.03, 1e-4, 1.0, true}, 50);
    clock.add_output_schedule(0.1);
    clock.accept(30);
    clock.accept(30);  // t = 0.06, no growth (30 > 16)
    REQUIRE(clock.next_dt() == Approx(0.02).epsilon(8 * eps));
    REQUIRE(clock.reject(StepFailure::outer_not_converged, 50) == AfterFailure::retry);
    CHECK(clock.next_dt() == Approx(0.01).epsilon(8 * eps));
  }
  SECTION("several schedules: each is due at its own times, both at shared ones") {
    TimeStepController clock(TimeControl{0.2, 0.01, 1e-4, 0.01, false}, 50);
    const auto fields = clock.add_output_schedule(0.1);
    const auto probe = clock.add_output_schedule(0.04);
    std::vector<double> field_times, probe_times;
    while (!clock.finished()) {
      clock.accept(5);
      if (clock.output_due(fields)) field_times.push_back(clock.time());
      if (clock.output_due(probe)) probe_times.push_back(clock.time());
    }
    CHECK(field_times == std::vector<double>{0.1, 2 * 0.1});
    CHECK(probe_times == std::vector<double>{0.04, 2 * 0.04, 3 * 0.04, 4 * 0.04, 5 * 0.04});
    CHECK(clock.statistics().steps == 20);
  }
}

TEST_CASE("a restart continues the output times of the original run", "[time-step]") {
  TimeStepController clock(TimeControl{1.0, 0.01, 1e-4, 0.01, false}, 50, 0.25);
  clock.add_output_schedule(0.1);
  CHECK(clock.time() == 0.25);
  CHECK(clock.next_output_time() == 3 * 0.1);
  // Starting on an output time: that output is the start's, the next one follows.
  TimeStepController on_output(TimeControl{1.0, 0.01, 1e-4, 0.01, false}, 50, 0.2);
  on_output.add_output_schedule(0.1);
  CHECK(on_output.next_output_time() == 3 * 0.1);
  CHECK(TimeStepController(TimeControl{1.0, 0.01, 1e-4, 0.01, false}, 50).next_output_time() ==
        std::numeric_limits<double>::infinity());
}

TEST_CASE("counters for the benchmark line", "[time-step]") {
  TimeStepController clock(TimeControl{1.0, 0.1, 0.01, 0.1, true}, 50);
  clock.accept(8);  // 0.1; would grow, but dt_max = 0.1
  REQUIRE(clock.reject(StepFailure::outer_not_converged, 50) == AfterFailure::retry);
  clock.accept(20);  // 0.05; 20 > 16 iterations: no growth
  clock.accept(10);  // 0.05
  const TimeStepStatistics& st = clock.statistics();
  CHECK(st.steps == 3);
  CHECK(st.retries == 1);
  CHECK(st.min_dt == 0.05);
  CHECK(st.max_dt == 0.1);
  CHECK(st.mean_dt() == Approx(0.2 / 3).epsilon(4 * eps));
  CHECK(st.outer_iterations == 8 + 50 + 20 + 10);
  CHECK(st.outer_iterations_per_step() == Approx(88.0 / 3).epsilon(4 * eps));
  CHECK(st.summary() == "3 steps (1 retried), dt mean 6.7e-2 s min 5.0e-2 s max 1.0e-1 s, 29.3 outer iterations per step");
  CHECK(clock.last_outer_iterations() == 10);
}

TEST_CASE("settings outside the rules are refused", "[time-step]") {
  CHECK_THROWS_AS(TimeStepController(TimeControl{1.0, 1e-3, 2e-3, 1e-2, true}, 50), std::invalid_argument);
  CHECK_THROWS_AS(TimeStepController(TimeControl{1.0, 1e-3, 1e-4, 1e-4, true}, 50), std::invalid_argument);
  CHECK_THROWS_AS(TimeStepController(TimeControl{1.0, 1e-3, 1e-4, 1e-2, true}, 0), std::invalid_argument);
  CHECK_THROWS_AS(TimeStepController(TimeControl{1.0, 1e-3, 1e-4, 1e-2, true}, 50, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(TimeStepController(TimeControl{1.0, 1e-3, 1e-4, 1e-2, true}, 50, 0.0, TimeStepPolicy{0.3, 1.1, 1.0}),
                  std::invalid_argument);
  TimeStepController clock(TimeControl{1.0, 1e-3, 1e-4, 1e-2, true}, 50);
  CHECK_THROWS_AS(clock.add_output_schedule(0.0), std::invalid_argument);
}

TEST_CASE("the progress line", "[time-step]") {
  const ProgressLine line(3.0);
  // 2.8766 s left at 0.1234 s per `wall` seconds: ETA = wall 2.8766 / 0.1234 = 192 s.
  CHECK(line.format(0.1234, 1.2e-4, 7, 192.0 * 0.1234 / 2.8766) ==
        "t = 0.1234 s / 3 s (4.1%)  dt = 1.2e-4 s  outer 7  ETA 3m12s");
  // 0.5 s of 3 s in 10 s: 2.5 s left at 0.05 s/s -> 50 s.
  CHECK(line.format(0.5, 1e-3, 12, 10.0) == "t = 0.5000 s / 3 s (16.7%)  dt = 1.0e-3 s  outer 12  ETA 50s");
  CHECK(line.format(0.0, 1e-3, 0, 0.0) == "t = 0.0000 s / 3 s (0.0%)  dt = 1.0e-3 s  outer 0  ETA --");
  CHECK(line.format(3.0, 2.5e-3, 4, 100.0) == "t = 3.0000 s / 3 s (100.0%)  dt = 2.5e-3 s  outer 4  ETA 0s");
  // A short run prints t finer; a restart measures the rate from its own start.
  CHECK(ProgressLine(0.05).format(0.0125, 5e-6, 3, 1.0) ==
        "t = 0.012500 s / 0.05 s (25.0%)  dt = 5.0e-6 s  outer 3  ETA 3s");
  CHECK(ProgressLine(3.0, 1.0).format(2.0, 0.01, 5, 60.0) ==
        "t = 2.0000 s / 3 s (66.7%)  dt = 1.0e-2 s  outer 5  ETA 1m00s");

  CHECK(format_duration(0.0) == "0s");
  CHECK(format_duration(59.4) == "59s");
  CHECK(format_duration(59.6) == "1m00s");
  CHECK(format_duration(192.0) == "3m12s");
  CHECK(format_duration(3600.0) == "1h00m");
  CHECK(format_duration(7380.0) == "2h03m");
  CHECK(format_duration(183600.0) == "2d03h");
  CHECK(format_duration(std::numeric_limits<double>::infinity()) == "--");
}
