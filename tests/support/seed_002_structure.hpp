#pragma once
// Seed 002's hydraulic structure (El Shamy & Aydin 2008, Table 1), as the levee's scene gives it:
// 0.05 m along x and y, 0.065 m tall, spheres of 2 mm, the base spaced one radius apart and the
// walls one diameter, standing on the ground at z = 0.097 m with the upstream water at lower x.
// The prototype's 6.5 x 5 x 5 m block of 2,000 kg/m3 at 1/100 scale weighs
// 2000 x 0.05 x 0.05 x 0.065 = 0.325 kg.
#include "quicksand/scene/scene.hpp"

namespace testing {

inline quicksand::scene::Structure seed_002_structure() {
  quicksand::scene::Structure s;
  s.name = "structure";
  s.box.min = {0.25, 0.0, 0.097};
  s.box.max = {0.30, 0.05, 0.162};
  s.sphere_diameter = 2e-3;
  s.base_spacing = 1e-3;
  s.wall_spacing = 2e-3;
  s.mass = 0.325;
  s.upstream_side = -1;
  return s;
}

}  // namespace testing
