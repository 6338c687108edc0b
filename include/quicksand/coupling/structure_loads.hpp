#pragma once
// The water's loads on a structure standing on the bed, out of the fluid mesh (seed 002: El Shamy
// & Aydin 2008, J. Geotech. Geoenviron. Eng. 134, 1385, Fig. 6, its hydraulic structure's free
// body): the pore water's uplift U under the impervious base and the upstream water's thrust F_x
// on the face towards it, the hydrostatic p = rho_f g (h_w - z) over the water's depth h_w above
// the ground. The structure's weight W is the DEM's gravity on its spheres, and the soil's
// reaction its contacts. Each load is spread over the spheres of its face, each sphere taking the
// pressure at its own place over an equal share of the face's area, so that the loads' moment
// about the body's centre comes with them.
#include <functional>
#include <vector>

#include "quicksand/dem/particles.hpp"
#include "quicksand/dem/structure.hpp"

namespace quicksand::coupling {

struct MemberLoad {
  std::size_t sphere = 0;                         // index into the particles
  dem::Vector3 force = dem::Vector3::Zero();      // [N]
};

// The loads on one structure's spheres. `member_of_shell[k]` is the index in `spheres` of the
// shell's sphere k (dem::box_shell's order). `pressure_at_ground(x, y)` is the pore pressure at
// the mesh's top (the ground) under (x, y) [Pa]; `upstream_pressure` the upstream water's at the
// ground [Pa], `ground` the ground's height [m], `water_weight` rho_f |g| [N/m3] and
// `upstream_side` the side of the upstream water along the body's x (-1: towards x-min).
// The base's normal and the body's x axis are taken from the base's corner spheres as they are
// now, so that the loads turn with the body. The loads are appended to `out`.
void structure_water_loads(const scene::Structure& structure, const dem::StructureSpheres& shell,
                           const std::vector<std::size_t>& member_of_shell, const dem::Particles& spheres,
                           const std::function<double(double, double)>& pressure_at_ground, double upstream_pressure,
                           double ground, double water_weight, std::vector<MemberLoad>& out);

}  // namespace quicksand::coupling
