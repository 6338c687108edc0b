#pragma once
// The fluid solver's settings from a scene: what the two-fluid model and CFD-DEM both hand it.
#include <vector>

#include "quicksand/fluid/flow_solver.hpp"
#include "quicksand/scene/scene.hpp"

namespace quicksand {

// `phase_densities`: the fluid's first, then one per solid phase of the grid [kg/m3].
FlowSettings flow_settings(const scene::Scene& scene, std::vector<double> phase_densities);

}  // namespace quicksand
