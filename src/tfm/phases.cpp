#include "quicksand/tfm/phases.hpp"

#include <stdexcept>

namespace quicksand::tfm {

PhaseTable::PhaseTable(const scene::Scene& scene) : fluid_{scene.fluid.density, scene.fluid.viscosity} {
  densities_.push_back(fluid_.density);
  for (const scene::SolidPhase& s : scene.solids) {
    solids_.push_back({s.name, s.density, s.diameter, s.restitution, s.friction_angle, s.max_packing});
    densities_.push_back(s.density);
    diameters_.push_back(s.diameter);
    max_packings_.push_back(s.max_packing);
  }
}

const SolidPhase& PhaseTable::solid(int phase) const {
  if (phase < 1 || phase > solid_count())
    throw std::out_of_range("PhaseTable::solid: phase " + std::to_string(phase) + " is not a solid (1 .. " +
                            std::to_string(solid_count()) + ")");
  return solids_[static_cast<std::size_t>(phase - 1)];
}

int PhaseTable::find_solid(std::string_view name) const {
  std::string known;
  for (int phase = 1; phase <= solid_count(); ++phase) {
    if (solid(phase).name == name) return phase;
    known += (known.empty() ? "\"" : ", \"") + solid(phase).name + "\"";
  }
  throw std::invalid_argument("no solid phase is called \"" + std::string(name) + "\" (the solids: " +
                              (known.empty() ? std::string("none") : known) + ")");
}

std::string PhaseTable::describe(int phase) const {
  return phase == fluid_index ? std::string("the fluid") : "solid \"" + solid(phase).name + "\"";
}

}  // namespace quicksand::tfm
