#pragma once
// A run of a scene over an engine (run/engine.hpp), whichever engine: the time loop and what is
// common to every run, all into scene.output.directory:
//
//   fields.xmf, fields_<step>.h5   the fields at t = 0, every output.fields_every and at the end
//                                  (also the last good state of a run that gives up); <step> the
//                                  run's accepted steps so far
//   probe_<probe>_<field>.csv      at t = 0 and every probe's `every`
//   monitor_<monitor>.csv          at t = 0 and at the first step on or after every `every`
//   protocol.csv                   one row per step of a [protocol]
//   checkpoint.h5                  the run's whole state (io/checkpoint.hpp) every
//                                  output.checkpoint_every and at the end
//
// and the engine's own files (write_state, write_monitors). The loop, after each accepted step:
// the field output, the probes, the monitors and the engine's monitors when due, the protocol's
// observation (and its next pressure, or the run's end), then the checkpoint when due, so that a
// restart continues with the next step.
//
// Restart (options.restart): the run continues from checkpoint.h5 in the output directory, with
// the scene it was written with (time.end may differ): the engine takes up its state, the
// outputs continue their files (io::RunOutput's restart), the protocol its step, and the bed's
// initial height (the heave's reference) is the checkpoint's.
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "quicksand/run/engine.hpp"
#include "quicksand/run_options.hpp"
#include "quicksand/scene/scene.hpp"

namespace quicksand::run {

// Where an engine starts: the scene's time control with --end applied, a restart's checkpoint
// (its vectors not yet read), and whether it may print start-up and progress lines.
struct Start {
  scene::TimeControl time;
  std::optional<io::CheckpointRecord> checkpoint;
  bool talk = false;
};
using EngineFactory = std::function<std::unique_ptr<Engine>(const Start&)>;

// Runs the scene with the engine `make` returns, on PETSC_COMM_WORLD (collective), and returns
// the engine's summary line. `engine_name` names the engine in checkpoints: a restart from
// another engine's is refused. Throws InputError before anything is written for an --end that
// is not > 0, an output directory that holds an earlier run (without options.overwrite) or no
// checkpoint to restart from, a checkpoint of another scene or engine or at or after the end,
// and what the engine refuses; RunGaveUp when the engine gives up, its last good state written.
std::string run_scene(const scene::Scene& scene, const RunOptions& options, const std::string& engine_name, const EngineFactory& make);

}  // namespace quicksand::run
