#include "quicksand/fluid/scene_settings.hpp"

#include "quicksand/fluid/initial_state.hpp"

namespace quicksand {

FlowSettings flow_settings(const scene::Scene& scene, std::vector<double> phase_densities) {
  FlowSettings settings;
  settings.density = std::move(phase_densities);
  for (int a = 0; a < 3; ++a) settings.gravity[a] = scene.domain.gravity[a];
  for (const auto& patch : scene.patches) {
    const bool pressure = patch.type == scene::PatchType::pressure_inflow || patch.type == scene::PatchType::pressure_outflow;
    settings.patch_pressure.push_back(pressure ? pressure_datum(scene, patch) : 0.0);
  }
  settings.momentum_relaxation = scene.numerics.under_relaxation.momentum;
  settings.pressure_relaxation = scene.numerics.under_relaxation.pressure;
  settings.linear_tolerance = scene.numerics.linear_tolerance;
  settings.convection = scene.numerics.convection;
  settings.fraction_convection = scene.numerics.fraction_convection;
  settings.coupled = scene.numerics.coupling == scene::OuterCoupling::coupled;
  settings.coupled_preconditioner = scene.numerics.coupled_preconditioner;
  return settings;
}

}  // namespace quicksand
