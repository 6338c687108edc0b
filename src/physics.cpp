#include "quicksand/physics.hpp"

#include <algorithm>
#include <sstream>

#include "quicksand/dem/from_scene.hpp"

namespace quicksand {

Physics resolve_physics(const scene::Scene& scene) {
  using scene::Model;
  const auto& k = scene.closures;
  Physics p{};
  p.model = scene.model;
  p.dimension = scene.domain.dimension;
  p.solid_phases = static_cast<int>(scene.solids.size());
  p.fluid_only = p.solid_phases == 0;
  const bool tfm = scene.model == Model::tfm;
  p.drag = p.fluid_only ? "none" : k.drag.model;
  p.solids_drag = tfm && p.solid_phases > 1 && k.solids_drag.model != "none";
  p.radial_distribution = (tfm && !p.fluid_only) ? k.radial_distribution.model : "none";
  p.kinetic_theory = tfm && !p.fluid_only && k.granular_temperature != scene::GranularTemperature::none;
  p.granular_temperature = (tfm && !p.fluid_only) ? k.granular_temperature : scene::GranularTemperature::none;
  p.friction = tfm && !p.fluid_only && k.friction.model != "none";
  p.packing = p.fluid_only ? "none" : k.packing.model;
  p.packing_per_cell = !p.fluid_only && k.packing.model != "constant";
  p.eps_star = k.eps_star;
  p.contact = tfm ? "none" : k.contact.model;
  p.rolling_resistance = !tfm && k.rolling_resistance.model != "none";
  p.void_fraction = scene.dem.void_fraction;
  p.disc_thickness = tfm ? 0.0 : dem::grain_shape(scene).thickness;
  p.clusters_from = tfm ? 0.0 : scene.dem.clusters_from;
  p.energy_budget = !tfm && scene.dem.energy_budget;
  auto any = [&](scene::PatchType type) {
    return std::any_of(scene.patches.begin(), scene.patches.end(), [&](const scene::Patch& patch) { return patch.type == type; });
  };
  p.pressure_inflow = any(scene::PatchType::pressure_inflow);
  p.velocity_inflow = any(scene::PatchType::velocity_inflow);
  p.pressure_outflow = any(scene::PatchType::pressure_outflow);
  return p;
}

std::vector<std::string> Physics::describe() const {
  std::vector<std::string> lines;
  auto on_off = [](bool on) { return on ? std::string("on") : std::string("off"); };
  lines.push_back("engine: " + std::string(model == scene::Model::tfm ? "two-fluid model (tfm)" : "CFD-DEM (cfd-dem)") + ", " +
                  std::to_string(dimension) + "D");
  lines.push_back("solid phases: " + std::to_string(solid_phases) + (fluid_only ? " (fluid alone)" : ""));
  lines.push_back("fluid-solid drag: " + drag);
  if (model == scene::Model::tfm) {
    lines.push_back("solid-solid drag: " + on_off(solids_drag));
    lines.push_back("granular temperature: " + std::string(scene::to_string(granular_temperature)) +
                    (granular_temperature == scene::GranularTemperature::algebraic ? " (local equilibrium)"
                     : granular_temperature == scene::GranularTemperature::pde     ? " (transport equation)"
                                                                                   : " (no kinetic-theory stress)"));
    lines.push_back("radial distribution: " + radial_distribution);
    lines.push_back("frictional stress (Schaeffer, below eps_star): " + on_off(friction));
  } else {
    lines.push_back("contact law: " + contact);
    lines.push_back("rolling resistance: " + on_off(rolling_resistance));
    std::ostringstream thickness;
    thickness << disc_thickness;
    std::ostringstream clusters;
    clusters << clusters_from;
    lines.push_back("grains: " + (disc_thickness > 0.0 ? "discs " + thickness.str() + " m thick, moving in the x-z plane (quasi-2D)" : std::string("spheres")) +
                    (clusters_from > 0.0 ? ", those of " + clusters.str() + " m and larger clusters of 7 discs" : std::string()));
    lines.push_back("void fraction: " + std::string(scene::to_string(void_fraction)));
    lines.push_back("energy budget (work and dissipation in dem.csv): " + on_off(energy_budget));
  }
  std::ostringstream eps;
  eps << eps_star;
  lines.push_back("packing: " + packing + (fluid_only ? "" : ", eps_star = " + eps.str() + (packing_per_cell ? " for the initial bed, recomputed per cell" : "")));
  std::string patches;
  if (pressure_inflow) patches += " pressure-inflow";
  if (velocity_inflow) patches += " velocity-inflow";
  if (pressure_outflow) patches += " pressure-outflow";
  lines.push_back("open boundaries:" + (patches.empty() ? std::string(" none (closed box)") : patches));
  return lines;
}

}  // namespace quicksand
