#pragma once
// A scene's sand as the DEM engine sees it: the same materials as the two-fluid model (density,
// restitution) with their DEM properties, the box with its periodic axes, gravity and the time-step
// rules of the scene's [dem] table.
#include <filesystem>

#include "quicksand/dem/engine.hpp"
#include "quicksand/dem/particles.hpp"
#include "quicksand/dem/size_sampler.hpp"
#include "quicksand/scene/scene.hpp"

namespace quicksand::dem {

// One material per solid phase, in order, then one per structure ([[dem.structures]]: the first
// phase's contact properties at the structure's sphere density); the walls are the box's sides on every non-periodic
// axis, with the scene's wall material and the first phase's restitution (the scene gives walls
// none of their own). A patch that lets sand through (a pressure outflow, a pressure inflow
// with solids_pass) is an opening in its wall, and a side that is all one such patch has no
// wall: spheres leave there (CfdDem takes out those whose centre has left the box). Other
// patches (screens, velocity inflows) hold the spheres back like walls.
// With dem.headroom the box reaches that far above the domain (the fluid mesh), its top a closed
// wall with no openings. The skin is the scene's fraction of the largest diameter. Throws std::invalid_argument for a
// scene the engine cannot run (2D, or no DEM contact law).
DemSettings dem_settings(const scene::Scene& scene);

// The material index of structure s's spheres: after the solid phases'.
inline int structure_material(const scene::Scene& scene, std::size_t s) { return static_cast<int>(scene.solids.size() + s); }

// The scene's structures as the engine's clumps: structure s's members are the spheres of its
// material (structure_material), in `particles`' order. A structure that has no sphere there is
// std::invalid_argument.
std::vector<Clump> structure_clumps(const scene::Scene& scene, const Particles& particles);

// The scene's grains (dem.grain_shape): spheres, or discs as thick as the domain along y.
GrainShape grain_shape(const scene::Scene& scene);

// The diameters of a phase: its size distribution, or its one diameter, weighted for the grains'
// shape (a sieve class's mass fraction holds count x mean(d^3) of spheres, of d^2 of discs).
SizeSampler size_sampler(const scene::SolidPhase& phase, const GrainShape& shape = {}, double clusters_from = 0.0);
// The scene's sampler of solid `phase`: its grain shape and clusters.
SizeSampler size_sampler(const scene::Scene& scene, std::size_t phase);

// The contact time that sets a scene's DEM step: characteristic_contact_time for the smallest
// sphere each phase's sizes can hold (so it holds for any packing of the scene) [s].
double scene_contact_time(const scene::Scene& scene, const DemSettings& settings);

// The particles a CFD-DEM run starts from (scene::DemPacking): read from `file` if it exists,
// else made from the scene's initial regions and saved there. Making them: each region holding
// solids gets eps_s times its volume of spheres drawn from the phase's size distribution,
// inserted at insertion_fraction into a box of the region's cross-section standing on the
// region's bottom (as tall as that needs; the settling box grows above the domain if it must),
// then settled under the buoyant gravity g (1 - rho_f/rho_s) with the packing friction, in
// still fluid, until the kinetic energy is below rest_energy sum m g' d. The settled spheres
// start at rest, with their contacts' tangential springs. With [[dem.structures]] the settled bed
// then gets each structure (box_shell) in its box: the grains that reach into the box are taken
// out, and bed and structures (clumps) settle again together, from no springs, to the same rest
// energy (counted over the grains and the structures). One solid phase, gravity along -z. Throws InputError naming the scene key (or
// the file) when it cannot: a bed that does not come to rest, a settled bed above the domain,
// a file made from another scene (its "made from" line, packing_provenance, differs: the box,
// the sand, the regions or the packing settings changed since).
struct ScenePacking {
  Particles particles;
  ContactHistory history;      // the settled contacts' tangential springs
  std::vector<Clump> clusters; // the clustered grains (dem.clusters_from), members as indices into particles
  bool loaded = false;         // read from the file (false: made now and saved to it)
  double settle_time = 0;      // [s] simulated settling (made now)
  long settle_steps = 0;
  double settle_seconds = 0;   // wall time of making it
  double lid_travel = 0;       // [m] the compaction lid's (dem.packing.compaction), made now
  double lid_force = 0;        // [N] the most the lid carried on its way down
};
ScenePacking scene_packing(const scene::Scene& scene, const std::filesystem::path& file);

// What a scene's packing is made from, on one line of `key=value;` items: the box, gravity, the
// fluid's density, the sand (sizes, density, contact properties), the walls' material, the
// initial regions and the [dem.packing] settings, numbers to 17 digits.
std::string packing_provenance(const scene::Scene& scene);

}  // namespace quicksand::dem
