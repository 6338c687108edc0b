#pragma once
// What a scene switches on, resolved once: the solvers allocate and loop over only this, and
// `quicksand check` prints it so a user sees what the scene pays for.
#include <string>
#include <vector>

#include "quicksand/scene/scene.hpp"

namespace quicksand {

struct Physics {
  scene::Model model;
  int dimension;
  int solid_phases;
  bool fluid_only;                   // no solid phase at all
  std::string drag;                  // fluid-solid law, "none" without solids
  bool solids_drag;                  // solid-solid drag (several phases)
  std::string radial_distribution;
  bool kinetic_theory;               // TFM viscous-regime solids stress
  scene::GranularTemperature granular_temperature;
  bool friction;                     // Schaeffer plastic regime below eps_star
  std::string packing;               // "constant" or a mixture packing model
  bool packing_per_cell;             // eps_star recomputed from the local mixture
  double eps_star;
  std::string contact;               // DEM only
  bool rolling_resistance;           // DEM only
  scene::VoidFraction void_fraction; // DEM only
  double disc_thickness = 0;  // CFD-DEM: > 0 for discs (dem.grain_shape) of that thickness [m], 0 for spheres
  double clusters_from = 0;   // CFD-DEM: grains this large are clusters of seven discs (dem.clusters_from) [m]; 0: none
  bool energy_budget;                // DEM only: the work and dissipation sums
  bool pressure_inflow, velocity_inflow, pressure_outflow;

  // One line per physics item, for `quicksand check`.
  std::vector<std::string> describe() const;
};

Physics resolve_physics(const scene::Scene& scene);

}  // namespace quicksand
