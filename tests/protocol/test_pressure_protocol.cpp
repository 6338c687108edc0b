// The pressure protocols' decisions on made-up observations: a step ends when held long
// enough, at rest and with a steady discharge; an unsettled step goes on to the next at hold_max;
// a heave above the limit ends the protocol as a failure; the last step ends it as done. A ramp
// rises at its rate, records every record_every and ends at its end or at the failure.
#include <catch2/catch.hpp>

#include <algorithm>
#include <stdexcept>

#include "quicksand/protocol/pressure_protocol.hpp"

using namespace quicksand;
using protocol::Decision;
using protocol::Observation;

namespace {

scene::PressureProtocol settings() {
  scene::PressureProtocol s;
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
  protocol::PressureProtocol steps(settings(), 0.0);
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
  protocol::PressureProtocol steps(settings(), 0.0);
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
  scene::PressureProtocol one = settings();
  one.pressures = {50.0};
  protocol::PressureProtocol steps(one, 1.0);
  CHECK(steps.observe({1.05, 0.0, 1e-3, 0.0}) == Decision::hold);
  CHECK(steps.observe({1.1, 0.0, 1e-3, 0.0}) == Decision::finished);
  CHECK(steps.finished());
  CHECK_FALSE(steps.failed());
}

namespace {

// Seed 002's rising head: from 1 m of head (9,810 Pa) at 100 Pa/s to 4.1 m (40,221 Pa), a record
// every 10 s.
scene::PressureProtocol ramp() {
  scene::PressureProtocol s;
  s.enabled = true;
  s.kind = scene::ProtocolKind::ramped_pressure;
  s.patch = "upstream";
  s.patch_index = 0;
  s.start_pressure = 9810.0;
  s.rate = 100.0;
  s.end_pressure = 40221.0;
  s.record_every = 10.0;
  s.failure_heave = 0.1;
  return s;
}

}  // namespace

TEST_CASE("ramped pressure: the pressure rises at the rate from the run's start and stops at its end", "[protocol]") {
  const protocol::PressureProtocol rising(ramp(), 0.0);
  CHECK(rising.pressure_at(0.0) == 9810.0);
  CHECK(rising.pressure_at(16.0) == Approx(9810.0 + 1600.0).epsilon(1e-15));  // 16 s at 100 Pa/s
  CHECK(rising.pressure_at(304.11) == Approx(40221.0).epsilon(1e-12));
  CHECK(rising.pressure_at(400.0) == 40221.0);  // held at the end
  CHECK(rising.pressure_at(-1.0) == 9810.0);
}

TEST_CASE("ramped pressure: with ramp_after the start pressure holds that long, then rises at the rate", "[protocol]") {
  scene::PressureProtocol settings = ramp();
  settings.ramp_after = 5.0;
  const protocol::PressureProtocol rising(settings, 0.0);
  CHECK(rising.pressure_at(0.0) == 9810.0);
  CHECK(rising.pressure_at(5.0) == 9810.0);
  CHECK(rising.pressure_at(21.0) == Approx(9810.0 + 1600.0).epsilon(1e-15));  // 16 s of the rise at 100 Pa/s
  CHECK(rising.pressure_at(5.0 + 304.11) == Approx(40221.0).epsilon(1e-12));
  CHECK(rising.pressure_at(400.0) == 40221.0);
}

TEST_CASE("ramped pressure: a record every record_every, the last at the ramp's end or at the heave's failure", "[protocol]") {
  protocol::PressureProtocol rising(ramp(), 0.0);
  int records = 0;
  double t = 0.0;
  Decision d = Decision::hold;
  for (; d != Decision::finished; t += 0.5) {
    d = rising.observe({t, 1e-6, 1e-4, 0.001});
    if (d == Decision::hold) continue;
    ++records;
    const protocol::StepRecord& r = rising.last_record();
    CHECK(r.pressure == Approx(std::min(9810.0 + 100.0 * t, 40221.0)).epsilon(1e-15));
    CHECK_FALSE(r.failed);
    CHECK_FALSE(r.settled);
    if (d == Decision::next_step) CHECK(r.end - r.start == Approx(10.0));
  }
  // 304.11 s of ramp: records at 10, 20, ..., 300 s and the last at the end (304.5 s, the first
  // observation past it).
  CHECK(records == 31);
  CHECK(rising.last_record().end == Approx(304.5));
  CHECK_FALSE(rising.failed());
  CHECK(rising.outcome() == "the ramp reached 40221 Pa without failure");

  protocol::PressureProtocol failing(ramp(), 0.0);
  CHECK(failing.observe({5.0, 1e-6, 1e-4, 0.05}) == Decision::hold);
  CHECK(failing.observe({12.0, 1e-6, 1e-4, 0.05}) == Decision::next_step);
  CHECK(failing.observe({13.0, 1e-3, 1e-3, 0.2}) == Decision::finished);  // heaved: ends at once
  CHECK(failing.failed());
  CHECK(failing.last_record().pressure == Approx(9810.0 + 1300.0));
  CHECK(failing.last_record().step == 1);
  CHECK(failing.outcome() == "the bed failed on the ramp at 11110 Pa (t = 13 s)");
}

TEST_CASE("ramped pressure: a checkpoint keeps where the ramp stood", "[protocol]") {
  protocol::PressureProtocol rising(ramp(), 0.0);
  for (double t = 0.5; t <= 25.0; t += 0.5) rising.observe({t, 1e-6, 1e-4, 0.001});
  io::CheckpointRecord record;
  rising.save(record);
  protocol::PressureProtocol restored(ramp(), 0.0);
  restored.restore(record);
  CHECK(restored.step() == rising.step());
  CHECK(restored.pressure_at(27.0) == rising.pressure_at(27.0));
  for (double t = 25.5; t <= 45.0; t += 0.5)
    CHECK(restored.observe({t, 1e-6, 1e-4, 0.001}) == rising.observe({t, 1e-6, 1e-4, 0.001}));
  CHECK(restored.last_record().end == rising.last_record().end);
  // A record far past the ramp's records is another protocol's.
  record.set("protocol.step", 500.0);
  CHECK_THROWS_AS(restored.restore(record), std::runtime_error);
}
