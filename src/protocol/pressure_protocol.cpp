#include "quicksand/protocol/pressure_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "quicksand/format.hpp"

namespace quicksand::protocol {

PressureProtocol::PressureProtocol(const scene::PressureProtocol& settings, double start_time)
    : settings_(settings), step_start_(start_time), ramp_start_(start_time + (settings.kind == scene::ProtocolKind::ramped_pressure ? settings.ramp_after : 0.0)) {
  if (!settings_.enabled) throw std::invalid_argument("pressure protocol: not enabled");
  if (!ramped() && settings_.pressures.empty()) throw std::invalid_argument("stepped pressure: no steps");
  if (ramped() && !(settings_.rate > 0.0 && settings_.end_pressure > settings_.start_pressure && settings_.record_every > 0.0))
    throw std::invalid_argument("ramped pressure: needs rate > 0, end_pressure > start_pressure and record_every > 0");
}

double PressureProtocol::pressure_at(double time) const {
  if (!ramped()) return settings_.pressures[step_];
  return std::min(settings_.start_pressure + settings_.rate * std::max(time - ramp_start_, 0.0), settings_.end_pressure);
}

std::size_t PressureProtocol::ramp_records() const {
  // One record every record_every to the ramp's end (the hold before it included), the last possibly shorter.
  return static_cast<std::size_t>(std::ceil((settings_.ramp_after + settings_.ramp_duration()) / settings_.record_every * (1.0 - 1e-12)));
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

// The first column is the step index: the rows of steps 0 .. completed - 1 are kept.
ProtocolWriter::ProtocolWriter(const std::filesystem::path& path, std::vector<io::CsvColumn> extra, std::size_t completed_steps)
    : csv_(path, columns(std::move(extra)), io::CsvRestart{static_cast<double>(completed_steps) - 0.5}) {}

namespace {
std::vector<double> numbers_of(const Observation& o) { return {o.time, o.fastest_speed, o.discharge, o.heave}; }
Observation observation_from(const double* v) { return {v[0], v[1], v[2], v[3]}; }
}  // namespace

void PressureProtocol::save(io::CheckpointRecord& record) const {
  record.set("protocol.step", static_cast<double>(step_));
  record.set("protocol.step_start", step_start_);
  record.set("protocol.finished", finished_ ? 1.0 : 0.0);
  record.set("protocol.failed", failed_ ? 1.0 : 0.0);
  std::vector<double> history;
  for (const Observation& o : history_)
    for (double v : numbers_of(o)) history.push_back(v);
  record.set("protocol.history", std::move(history));
  std::vector<double> last{static_cast<double>(record_.step), record_.pressure, record_.start, record_.end,
                           record_.settled ? 1.0 : 0.0, record_.failed ? 1.0 : 0.0};
  for (double v : numbers_of(record_.last)) last.push_back(v);
  record.set("protocol.last_record", std::move(last));
}

void PressureProtocol::restore(const io::CheckpointRecord& record) {
  const double step = record.number("protocol.step");
  const std::size_t steps = ramped() ? ramp_records() : settings_.pressures.size();
  if (!(step >= 0.0 && step < static_cast<double>(steps)))
    throw std::runtime_error(record.file.string() + ": the checkpoint's protocol is at step " + formatted("%g", step) + ", and the scene's has " +
                             std::to_string(steps) + (ramped() ? " records" : " steps"));
  step_ = static_cast<std::size_t>(step);
  step_start_ = record.number("protocol.step_start");
  finished_ = record.number("protocol.finished") != 0.0;
  failed_ = record.number("protocol.failed") != 0.0;
  const std::vector<double>& history = record.numbers("protocol.history");
  const std::vector<double>& last = record.numbers("protocol.last_record");
  if (history.size() % 4 != 0 || last.size() != 10)
    throw std::runtime_error(record.file.string() + ": the checkpoint's protocol history is not this version's");
  history_.clear();
  for (std::size_t i = 0; i < history.size(); i += 4) history_.push_back(observation_from(&history[i]));
  record_ = StepRecord{static_cast<std::size_t>(last[0]), last[1], last[2], last[3], last[4] != 0.0, last[5] != 0.0,
                       observation_from(&last[6])};
}

void ProtocolWriter::write(const StepRecord& r, double gradient, double porosity, const std::vector<double>& extra) {
  row_ = {static_cast<double>(r.step), r.pressure, gradient, r.start, r.end, r.settled ? 1.0 : 0.0, r.failed ? 1.0 : 0.0,
          r.last.discharge, porosity, r.last.heave, r.last.fastest_speed};
  row_.insert(row_.end(), extra.begin(), extra.end());
  csv_.write_row(row_);
}

std::string PressureProtocol::describe_last() const {
  const StepRecord& r = record_;
  char text[256];
  if (ramped()) {
    std::snprintf(text, sizeof text, "ramp at %g Pa (t = %.4g s)%s: discharge %.4g m/s, heave %.4f, fastest %.2g m/s", r.pressure, r.end,
                  r.failed ? ", failed (heave above protocol.failure_heave)" : "", r.last.discharge, r.last.heave, r.last.fastest_speed);
    return text;
  }
  std::snprintf(text, sizeof text, "step %zu at %g Pa %s after %.3g s: discharge %.4g m/s, heave %.4f, fastest %.2g m/s", r.step,
                r.pressure, r.failed ? "failed (heave above protocol.failure_heave)" : r.settled ? "settled" : "held to hold_max, not settled",
                r.end - r.start, r.last.discharge, r.last.heave, r.last.fastest_speed);
  return text;
}

std::string PressureProtocol::outcome() const {
  char text[128];
  if (ramped()) {
    if (failed_)
      std::snprintf(text, sizeof text, "the bed failed on the ramp at %g Pa (t = %.4g s)", record_.pressure, record_.end);
    else if (finished_)
      std::snprintf(text, sizeof text, "the ramp reached %g Pa without failure", settings_.end_pressure);
    else
      std::snprintf(text, sizeof text, "stopped at time.end on the ramp");
    return text;
  }
  if (failed_)
    std::snprintf(text, sizeof text, "the bed failed at step %zu (%g Pa)", record_.step, record_.pressure);
  else if (finished_)
    std::snprintf(text, sizeof text, "every step settled");
  else
    std::snprintf(text, sizeof text, "stopped at time.end in step %zu", step_);
  return text;
}

Decision PressureProtocol::observe(const Observation& o) {
  if (finished_) return Decision::finished;
  if (ramped()) {
    const bool heaved = o.heave > settings_.failure_heave;
    const bool ramp_done = o.time >= ramp_start_ + settings_.ramp_duration() * (1.0 - 1e-12);
    if (!heaved && !ramp_done && o.time < step_start_ + settings_.record_every * (1.0 - 1e-9)) return Decision::hold;
    record_ = StepRecord{step_, pressure_at(o.time), step_start_, o.time, false, heaved, o};
    step_start_ = o.time;
    if (heaved || ramp_done) {
      finished_ = true;
      failed_ = heaved;
      return Decision::finished;
    }
    ++step_;
    return Decision::next_step;
  }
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
