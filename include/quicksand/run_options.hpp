#pragma once
// What `quicksand run` asks of a run, whichever engine takes it.
#include <optional>

namespace quicksand {

struct RunOptions {
  bool overwrite = false;            // replace the outputs of an earlier run in the output directory
  bool restart = false;              // continue the run in the output directory from its checkpoint
  std::optional<double> end_time;    // run to this time instead of the scene's time.end [s]
  bool quiet = false;                // no start-up lines and no progress lines on stdout
  int threads = 1;                   // CFD-DEM: threads of the DEM's contact loop
};

}  // namespace quicksand
