#pragma once
// What a run (run/run.hpp) asks of an engine: the two-fluid model (tfm/run_two_fluid.hpp) and
// CFD-DEM (coupling/run_cfd_dem.hpp) each implement it. An engine owns its model and its clock,
// the rules by which it steps (the two-fluid model's adaptive step that lands on output times
// and retries a failed step at half its size; CFD-DEM's fixed fluid step of whole DEM steps);
// the run owns what is common: the outputs, the protocol, the checkpoint and the summary.
#include <cstddef>
#include <string>
#include <vector>

#include "quicksand/errors.hpp"
#include "quicksand/io/checkpoint.hpp"
#include "quicksand/io/csv_writer.hpp"
#include "quicksand/io/run_output.hpp"

namespace quicksand::run {

// An accepted step, or the engine's giving up (its state then the last good one, at time()).
struct StepTaken {
  bool gave_up = false;
  std::string give_up_message;  // one sentence: the time, what failed, and what the engine tried
  double dt = 0;                // the accepted step's size [s]
  int outer_iterations = 0;     // of the accepted step
};

// The bed as the protocol watches it: height and porosity from the solids' centroid, the
// fastest solids speed, and the discharge (Darcy) velocity through the protocol's patch.
struct BedReading {
  double height = 0, porosity = 1, fastest_speed = 0, discharge = 0;
};

// What the run measured of itself, for the engine's summary line.
struct RunTimes {
  double start_time = 0, end_time = 0;  // simulated span [s]
  double setup_seconds = 0;             // wall time before the time loop
  double loop_seconds = 0;              // wall time of the time loop, outputs included
  long field_outputs = 0;
  std::string protocol;                 // "", or how a [protocol] ended
};

class Engine {
 public:
  virtual ~Engine() = default;

  // The fields the outputs read.
  virtual io::FlowFields& fields() = 0;

  // The clock: the time of the last accepted step [s], and whether it reached the end.
  virtual double time() const = 0;
  virtual bool finished() const = 0;
  // Outputs every `every` seconds: add_output_schedule returns its index; after each accepted
  // step output_due says, once per schedule, whether the step reached one of its times.
  virtual std::size_t add_output_schedule(double every) = 0;
  virtual bool output_due(std::size_t schedule) = 0;

  // One accepted step from time(), with whatever retries the engine's rules allow.
  virtual StepTaken step() = 0;

  // The protocol's view of the bed and its patch; the extra columns of protocol.csv.
  virtual BedReading bed() = 0;
  virtual void set_patch_pressure(int patch, double pressure) = 0;
  virtual std::vector<io::CsvColumn> protocol_columns() const { return {}; }
  virtual std::vector<double> protocol_values() const { return {}; }

  // The engine's own outputs: with every field output (`step` the run's accepted steps so far),
  // and its monitors, at the start and after every accepted step. `initial_height` is the bed's
  // height at t = 0, the heave's reference.
  virtual void write_state(double /*time*/, long /*step*/) {}
  virtual void write_monitors(bool /*at_start*/, double /*initial_height*/) {}

  // The start-up lines after the outputs are made (talk only), the summary line, and the
  // suffix of each progress line.
  virtual void print_header(const io::RunOutput& output, double start_time) const = 0;
  virtual std::string summary(const RunTimes& times) const = 0;
  virtual std::string progress_suffix() const { return {}; }

  // A checkpoint: the engine's part of the record (its clock included) and its vectors.
  virtual void save(io::CheckpointRecord& record) = 0;
  virtual std::vector<io::CheckpointVector> checkpoint_vectors() = 0;
};

// The run gave up: the engine could not take the next step (its time step would fall below
// dt_min, a fixed step failed). The last good state is written; what() says why, `summary` is the
// engine's summary line of the run so far.
class RunGaveUp : public NumericalFailure {
 public:
  RunGaveUp(const std::string& message, std::string summary_) : NumericalFailure(message), summary(std::move(summary_)) {}
  std::string summary;
};

}  // namespace quicksand::run
