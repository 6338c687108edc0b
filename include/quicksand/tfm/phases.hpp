#pragma once
// The phases of a two-fluid run, built once from the scene: the fluid apart, then each solid with
// what the closures read of it. A phase's index is its field in the phase DMDA: 0 the fluid,
// 1 .. N the solids in the scene's order. Code asks the table for a solid by that index, or finds
// it by name, and never offsets into the scene's list of solids itself.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "quicksand/scene/scene.hpp"

namespace quicksand::tfm {

struct FluidPhase {
  double density;    // rho_f [kg/m3]
  double viscosity;  // mu_f [Pa s]
};

struct SolidPhase {
  std::string name;
  double density;         // rho_s [kg/m3]
  double diameter;        // d [m]
  double restitution;     // e [-]
  double friction_angle;  // phi [rad]
  double max_packing;     // eps_s,max of this size packed alone [-]
};

class PhaseTable {
 public:
  static constexpr int fluid_index = 0;

  explicit PhaseTable(const scene::Scene& scene);

  int count() const { return 1 + solid_count(); }  // the fluid and the solids
  int solid_count() const { return static_cast<int>(solids_.size()); }
  const FluidPhase& fluid() const { return fluid_; }
  // The solid of phase index `phase` (1 .. N); std::out_of_range for any other index.
  const SolidPhase& solid(int phase) const;
  // The phase index of the solid called `name`; std::invalid_argument naming the solids there are
  // when none is.
  int find_solid(std::string_view name) const;
  // "the fluid" or "solid \"<name>\"", as messages name a phase.
  std::string describe(int phase) const;
  // Per phase, the fluid first [kg/m3].
  const std::vector<double>& densities() const { return densities_; }
  double density(int phase) const { return densities_.at(static_cast<std::size_t>(phase)); }
  // A solid's entry in per-solid arrays (the mixture closures' spans, the scene's solids, the
  // initial state's fractions): the solids in phase order, the fluid left out.
  static std::size_t solid_entry(int phase) { return static_cast<std::size_t>(phase - 1); }
  // Per solid in phase order (entry solid_entry(phase)), as the mixture closures take them.
  std::span<const double> solid_diameters() const { return diameters_; }
  std::span<const double> solid_max_packings() const { return max_packings_; }
  // The friction angle of the packed mixture: the first solid's (seed 001 eq. 9 and Table 1 give
  // the plastic regime's viscosity of the first solid phase, mu^p_s1, for the whole bed).
  double mixture_friction_angle() const { return solids_.empty() ? 0.0 : solids_.front().friction_angle; }

 private:
  FluidPhase fluid_;
  std::vector<SolidPhase> solids_;
  std::vector<double> densities_, diameters_, max_packings_;
};

}  // namespace quicksand::tfm
