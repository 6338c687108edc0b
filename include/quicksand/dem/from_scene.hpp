#pragma once
// A scene's sand as the DEM engine sees it: the same materials as the two-fluid model (density,
// restitution) with their DEM properties, the box with its periodic axes, gravity and the time-step
// rules of the scene's [dem] table.
#include "quicksand/dem/engine.hpp"
#include "quicksand/dem/size_sampler.hpp"
#include "quicksand/scene/scene.hpp"

namespace quicksand::dem {

// One material per solid phase, in order; the walls are the box's sides on every non-periodic
// axis (inflow and outflow patches hold the spheres back like walls for now), with the scene's
// wall material and the first phase's restitution (the scene gives walls none of their own).
// The skin is the scene's fraction of the largest diameter. Throws std::invalid_argument for a
// scene the engine cannot run (2D, or no DEM contact law).
DemSettings dem_settings(const scene::Scene& scene);

// The diameters of a phase: its size distribution, or its one diameter.
SizeSampler size_sampler(const scene::SolidPhase& phase);

}  // namespace quicksand::dem
