#pragma once
// The box a DEM run lives in: its extent and which axes are periodic. On a periodic axis a
// sphere that leaves through one side comes back through the other, and two spheres interact
// through their nearest images (minimum image). Positions are wrapped back into the box only
// when the neighbour list is rebuilt, so between rebuilds a sphere may stand a little outside it.
#include <array>

#include "quicksand/dem/particles.hpp"

namespace quicksand::dem {

struct Domain {
  Vector3 origin = Vector3::Zero();    // [m]
  Vector3 length = Vector3::Ones();    // [m]; on a non-periodic axis only a hint, spheres may leave it
  std::array<bool, 3> periodic{false, false, false};

  // The position brought back into [origin, origin + length) on the periodic axes.
  Vector3 wrap(Vector3 x) const;
  // x_j - x_i to the nearest image of j.
  Vector3 minimum_image(const Vector3& x_i, const Vector3& x_j) const;
};

}  // namespace quicksand::dem
