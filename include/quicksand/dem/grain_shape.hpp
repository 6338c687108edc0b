#pragma once
// What a DEM grain is: a sphere, or a disc for quasi-2D runs. A disc (PFC2D's particle, seed 004)
// is a cylinder of the slab's thickness with its axis along y; discs move in the x-z plane and
// turn about y only, and their contacts are those of spheres of their radius whose centres lie in
// one plane. Mass, inertia, the fluid's volume and the size distribution's weighting follow the
// shape; nothing else differs.
#include <numbers>
#include <stdexcept>

namespace quicksand::dem {

struct GrainShape {
  enum class Kind { sphere, disc };
  Kind kind = Kind::sphere;
  double thickness = 0.0;  // a disc's, along y [m]

  static GrainShape disc(double thickness) {
    if (!(thickness > 0.0)) throw std::invalid_argument("a disc needs a positive thickness");
    return {Kind::disc, thickness};
  }
  bool is_disc() const { return kind == Kind::disc; }
  const char* name() const { return is_disc() ? "disc" : "sphere"; }  // for messages; plural with an "s"
  // 4/3 pi r^3, or pi r^2 T [m3]
  double volume(double radius) const {
    return is_disc() ? std::numbers::pi * radius * radius * thickness : 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  }
  // About a diameter (2/5 m r^2), or about the disc's axis (1/2 m r^2), the only axis it turns about.
  double inertia(double mass, double radius) const { return (is_disc() ? 0.5 : 0.4) * mass * radius * radius; }
  // A grain's volume goes as its diameter to this power (a sieve class's count per unit mass as 1/d^power).
  int size_power() const { return is_disc() ? 2 : 3; }
  bool operator==(const GrainShape&) const = default;
};

}  // namespace quicksand::dem
