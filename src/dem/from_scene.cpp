#include "quicksand/dem/from_scene.hpp"

#include <algorithm>
#include <stdexcept>

namespace quicksand::dem {
namespace {

Material material_of(const scene::DemMaterial& dem, double density, double restitution) {
  Material m;
  m.density = density;
  m.youngs_modulus = dem.youngs_modulus;
  m.poisson_ratio = dem.poisson_ratio;
  m.normal_stiffness = dem.normal_stiffness;
  m.tangential_stiffness = dem.tangential_stiffness;
  m.friction = dem.friction_coefficient;
  m.rolling_friction = dem.rolling_friction;
  m.restitution = restitution;
  return m;
}

}  // namespace

SizeSampler size_sampler(const scene::SolidPhase& phase) {
  return phase.size_distribution ? SizeSampler(*phase.size_distribution) : SizeSampler::single(phase.diameter);
}

DemSettings dem_settings(const scene::Scene& scene) {
  if (scene.domain.dimension != 3) throw std::invalid_argument("the DEM engine needs a 3D domain");
  if (scene.solids.empty()) throw std::invalid_argument("the DEM engine needs a solid phase");
  DemSettings s;
  const std::string& law = scene.closures.contact.model;
  if (law == "hertz-mindlin")
    s.contact_law = ContactLaw::hertz_mindlin;
  else if (law == "linear-spring-dashpot")
    s.contact_law = ContactLaw::linear_spring_dashpot;
  else
    throw std::invalid_argument("the DEM engine needs a contact law, not \"" + law + "\"");
  double largest_diameter = 0.0;
  for (const scene::SolidPhase& phase : scene.solids) {
    s.materials.push_back(material_of(phase.dem, phase.density, phase.restitution));
    largest_diameter = std::max(largest_diameter, size_sampler(phase).largest_diameter());
  }
  s.wall_material = material_of(scene.dem.wall, scene.solids.front().density, scene.solids.front().restitution);
  s.rolling_resistance = scene.closures.rolling_resistance.model != "none";
  for (int a = 0; a < 3; ++a) {
    s.domain.origin[a] = scene.domain.origin[a];
    s.domain.length[a] = scene.domain.length[a];
    s.domain.periodic[a] = scene.domain.periodic[a];
    s.gravity[a] = scene.domain.gravity[a];
    if (scene.domain.periodic[a]) continue;
    s.walls.push_back(PlaneWall{a, false, scene.domain.origin[a], 0.0});
    s.walls.push_back(PlaneWall{a, true, scene.domain.origin[a] + scene.domain.length[a], 0.0});
  }
  s.time_step = scene.dem.time_step;
  s.time_step_safety = scene.dem.time_step_safety;
  s.skin = scene.dem.skin * largest_diameter;
  return s;
}

}  // namespace quicksand::dem
