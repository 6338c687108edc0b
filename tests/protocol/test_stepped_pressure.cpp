// The stepped-pressure protocol's decisions on made-up observations: a step ends when held long
// enough, at rest and with a steady discharge; an unsettled step goes on to the next at hold_max;
// a heave above the limit ends the protocol as a failure; the last step ends it as done.
#include <catch2/catch.hpp>

#include "quicksand/protocol/stepped_pressure.hpp"

using namespace quicksand;
using protocol::Decision;
using protocol::Observation;

namespace {

scene::SteppedPressure settings() {
  scene::SteppedPressure s;
  s.enabled = true;
  s.patch = "inlet";
  s.patch_index = 0;
  s.pressures = {100.0, 200.0, 300.0};
  s.hold_min = 0.1;
  s.hold_max = 0.5;
  s.settled_speed = 1e-5;
  s.steady_discharge = 0.01;
  s.failure_heave = 0.1;
  return s;
}

}  // namespace

TEST_CASE("stepped pressure: a step ends at rest with a steady discharge, not before hold_min", "[protocol]") {
  protocol::SteppedPressure steps(settings(), 0.0);
  CHECK(steps.pressure() == 100.0);
  // At rest and steady from the start: still held until hold_min.
  double t = 0.0;
  for (; t < 0.1 - 1e-12; t += 0.01) CHECK(steps.observe({t, 0.0, 1e-3, 0.0}) == Decision::hold);
  CHECK(steps.observe({0.1, 0.0, 1e-3, 0.0}) == Decision::next_step);
  CHECK(steps.last_record().settled);
  CHECK_FALSE(steps.last_record().failed);
  CHECK(steps.last_record().end == 0.1);
  CHECK(steps.pressure() == 200.0);

  // A discharge still growing by 2% over each half of hold_min is not steady; a grain moving
  // faster than settled_speed is not at rest.
  t = 0.1;
  double discharge = 2e-3;
  for (int k = 1; k <= 10; ++k) {
    discharge *= 1.004;  // 2% over 0.05 s
    CHECK(steps.observe({t + 0.01 * k, 0.0, discharge, 0.0}) == Decision::hold);
  }
  // The discharge has not changed since k = 10: steady from k = 15 on, but a grain still moves.
  for (int k = 11; k <= 20; ++k) CHECK(steps.observe({t + 0.01 * k, 2e-5, discharge, 0.0}) == Decision::hold);
  // At rest as well: done.
  CHECK(steps.observe({t + 0.21, 0.0, discharge, 0.0}) == Decision::next_step);
  CHECK(steps.last_record().step == 1);
}

TEST_CASE("stepped pressure: an unsettled step goes on at hold_max, and a heave ends the protocol as a failure", "[protocol]") {
  protocol::SteppedPressure steps(settings(), 0.0);
  Decision last = Decision::hold;
  double t = 0.0;
  while (last == Decision::hold) last = steps.observe({t += 0.01, 1e-3, 1e-3, 0.01});
  CHECK(last == Decision::next_step);
  CHECK(t == Approx(0.5));
  CHECK_FALSE(steps.last_record().settled);
  CHECK_FALSE(steps.last_record().failed);
  CHECK(steps.observe({t + 0.01, 1e-3, 1e-3, 0.2}) == Decision::finished);
  CHECK(steps.finished());
  CHECK(steps.failed());
  CHECK(steps.last_record().failed);
  CHECK(steps.last_record().pressure == 200.0);
}

TEST_CASE("stepped pressure: the last step's end finishes the protocol without a failure", "[protocol]") {
  scene::SteppedPressure one = settings();
  one.pressures = {50.0};
  protocol::SteppedPressure steps(one, 1.0);
  CHECK(steps.observe({1.05, 0.0, 1e-3, 0.0}) == Decision::hold);
  CHECK(steps.observe({1.1, 0.0, 1e-3, 0.0}) == Decision::finished);
  CHECK(steps.finished());
  CHECK_FALSE(steps.failed());
}
