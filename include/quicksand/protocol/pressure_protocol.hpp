#pragma once
// The pressure protocols' decisions (scene::PressureProtocol): the run loop reports what it sees
// after every accepted step, and is told whether to hold the pressure, to go to the next step,
// or to stop. The same for either engine: the two-fluid model reports its fastest solids
// velocity where CFD-DEM reports its fastest particle.
//
// Ramped (seed 002's rising head): the pressure rises at the set rate from the run's start; a
// record every record_every, and the protocol ends at the heave's failure or at the ramp's end.
//
// Stepped (seed 003's procedure): a step ends settled at the first observation with
//   time held >= hold_min, fastest speed < settled_speed, and the discharge steady: its change
//   since the observation half of hold_min earlier below steady_discharge of its value;
// or unsettled at hold_max without that (a few grains still moving, or a bed creeping: the
// next step follows, and its record says so). The bed fails at once when the heave exceeds
// failure_heave. The failure, or the end of the last step, finishes the protocol.
#include <cstddef>
#include <deque>
#include <optional>

#include <string>
#include <vector>

#include "quicksand/io/checkpoint.hpp"
#include "quicksand/io/csv_writer.hpp"
#include "quicksand/scene/scene.hpp"

namespace quicksand::protocol {

// The bed's height from its solids' volume-weighted centroid: a uniform layer standing on z =
// bottom has its centroid at half its height, and a layer that expands uniformly keeps that, so
// the heave is the centroid's rise, read the same way from particles and from cells.
inline double bed_height(double bottom, double centroid) { return 2.0 * (centroid - bottom); }
// The porosity of that layer, of cross-section `area`, holding `solids_volume`.
inline double bed_porosity(double solids_volume, double area, double height) { return 1.0 - solids_volume / (area * height); }
// The hydraulic gradient across a bed of height h under an excess pressure difference dp:
// the head loss dp / (rho_f |g|) over the bed's thickness (seed 003's i).
inline double hydraulic_gradient(double excess_pressure, double fluid_density, double gravity, double height) {
  return excess_pressure / (fluid_density * gravity * height);
}

struct Observation {
  double time;           // [s]
  double fastest_speed;  // [m/s]
  double discharge;      // Darcy (superficial) velocity through the patch [m/s]
  double heave;          // bed height / initial bed height - 1 [-]
};

enum class Decision { hold, next_step, finished };

// How a step ended.
struct StepRecord {
  std::size_t step = 0;    // 0-based
  double pressure = 0;     // [Pa], in the patch's terms
  double start = 0, end = 0;  // [s]
  bool settled = false;    // came to rest with a steady discharge (false: held to hold_max, or the bed failed)
  bool failed = false;     // the heave passed failure_heave
  Observation last{};      // the step's last observation
};

// protocol.csv: one line per step, the columns both engines write, then `extra` (CFD-DEM's
// contact and kinetic-energy columns).
class ProtocolWriter {
 public:
  ProtocolWriter(const std::filesystem::path& path, std::vector<io::CsvColumn> extra);
  // Continues the file a checkpointed run left, keeping the rows of its first `completed_steps` steps.
  ProtocolWriter(const std::filesystem::path& path, std::vector<io::CsvColumn> extra, std::size_t completed_steps);
  void write(const StepRecord& record, double gradient, double porosity, const std::vector<double>& extra);

 private:
  io::CsvWriter csv_;
  std::vector<double> row_;
};

class PressureProtocol {
 public:
  PressureProtocol(const scene::PressureProtocol& settings, double start_time);

  // The patch's pressure at time t: the step's (stepped), or start_pressure + rate t up to
  // end_pressure (ramped; the run sets it before each of its steps, so that a step of dt takes
  // the pressure of its start: at seed 002's 100 Pa/s and dt = 1e-4 s, 0.01 Pa behind).
  double pressure_at(double time) const;
  double pressure() const { return pressure_at(step_start_); }
  std::size_t step() const { return step_; }
  bool finished() const { return finished_; }
  bool failed() const { return failed_; }

  // After each accepted step. On next_step the caller sets pressure(), the new step's. A ramp's
  // "steps" are its records, one every record_every (next_step at each), the last at the heave's
  // failure or at the ramp's end (finished).
  Decision observe(const Observation& observation);
  // Checkpoint and restart: the whole state under names starting with "protocol." (the settings
  // are the scene's), and back from such a record. restore throws std::runtime_error for a record
  // of another protocol (more steps than it has).
  void save(io::CheckpointRecord& record) const;
  void restore(const io::CheckpointRecord& record);
  // The step that the last next_step or finished ended.
  const StepRecord& last_record() const { return record_; }
  // That step in words, for the run's progress lines: "step 2 at 110 Pa settled after 0.05 s:
  // discharge 0.0062 m/s, heave 0.0010, fastest 3.1e-06 m/s".
  std::string describe_last() const;
  // How the protocol stands, for the run's summary: "the bed failed at step 5 (170 Pa)", "every
  // step settled", or "stopped at time.end in step 3".
  std::string outcome() const;

 private:
  bool ramped() const { return settings_.kind == scene::ProtocolKind::ramped_pressure; }
  std::size_t ramp_records() const;  // the ramp's records to its end
  scene::PressureProtocol settings_;
  std::size_t step_ = 0;
  double step_start_ = 0;
  double ramp_start_ = 0;  // the ramp's t = 0: the run's start (a restart keeps it: the scene's run starts at 0)
  bool finished_ = false, failed_ = false;
  std::deque<Observation> history_;  // this step's observations over the last half of hold_min
  StepRecord record_;
};

}  // namespace quicksand::protocol
