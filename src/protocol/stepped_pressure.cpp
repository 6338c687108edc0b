#include "quicksand/protocol/stepped_pressure.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace quicksand::protocol {

SteppedPressure::SteppedPressure(const scene::SteppedPressure& settings, double start_time)
    : settings_(settings), step_start_(start_time) {
  if (!settings_.enabled || settings_.pressures.empty()) throw std::invalid_argument("stepped pressure: no steps");
}

namespace {

std::vector<io::CsvColumn> columns(std::vector<io::CsvColumn> extra) {
  std::vector<io::CsvColumn> all{{"step", "1"},         {"pressure", "Pa"},         {"gradient", "1"},
                                 {"time_start", "s"},   {"time_end", "s"},          {"settled", "1"},   {"failed", "1"},
                                 {"discharge_velocity", "m/s"}, {"porosity", "1"}, {"heave", "1"},
                                 {"fastest_speed", "m/s"}};
  all.insert(all.end(), extra.begin(), extra.end());
  return all;
}

}  // namespace

ProtocolWriter::ProtocolWriter(const std::filesystem::path& path, std::vector<io::CsvColumn> extra)
    : csv_(path, columns(std::move(extra))) {}

void ProtocolWriter::write(const StepRecord& r, double gradient, double porosity, const std::vector<double>& extra) {
  row_ = {static_cast<double>(r.step), r.pressure, gradient, r.start, r.end, r.settled ? 1.0 : 0.0, r.failed ? 1.0 : 0.0,
          r.last.discharge, porosity, r.last.heave, r.last.fastest_speed};
  row_.insert(row_.end(), extra.begin(), extra.end());
  csv_.write_row(row_);
}

std::string SteppedPressure::describe_last() const {
  const StepRecord& r = record_;
  char text[256];
  std::snprintf(text, sizeof text, "step %zu at %g Pa %s after %.3g s: discharge %.4g m/s, heave %.4f, fastest %.2g m/s", r.step,
                r.pressure, r.failed ? "failed (heave above protocol.failure_heave)" : r.settled ? "settled" : "held to hold_max, not settled",
                r.end - r.start, r.last.discharge, r.last.heave, r.last.fastest_speed);
  return text;
}

std::string SteppedPressure::outcome() const {
  char text[128];
  if (failed_)
    std::snprintf(text, sizeof text, "the bed failed at step %zu (%g Pa)", record_.step, record_.pressure);
  else if (finished_)
    std::snprintf(text, sizeof text, "every step settled");
  else
    std::snprintf(text, sizeof text, "stopped at time.end in step %zu", step_);
  return text;
}

Decision SteppedPressure::observe(const Observation& o) {
  if (finished_) return Decision::finished;
  const double window = 0.5 * settings_.hold_min;
  history_.push_back(o);
  // Keep the newest observation at least `window` old, the reference of the discharge's change.
  while (history_.size() > 2 && history_[1].time <= o.time - window) history_.pop_front();
  const double held = o.time - step_start_;
  const Observation& reference = history_.front();
  const bool steady = reference.time <= o.time - window &&
                      std::abs(o.discharge - reference.discharge) <= settings_.steady_discharge * std::abs(o.discharge);
  const bool at_rest = o.fastest_speed < settings_.settled_speed;
  const bool heaved = o.heave > settings_.failure_heave;
  const bool settled = held >= settings_.hold_min * (1.0 - 1e-9) && at_rest && steady && !heaved;
  const bool timed_out = held >= settings_.hold_max * (1.0 - 1e-9);
  if (!settled && !timed_out && !heaved) return Decision::hold;

  record_ = StepRecord{step_, pressure(), step_start_, o.time, settled, heaved, o};
  history_.clear();
  step_start_ = o.time;
  if (heaved || step_ + 1 == settings_.pressures.size()) {
    finished_ = true;
    failed_ = heaved;
    return Decision::finished;
  }
  ++step_;
  return Decision::next_step;
}

}  // namespace quicksand::protocol
