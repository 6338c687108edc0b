// The CFD-DEM fluid: particles deposited into the two-fluid model's fluid solver.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "quicksand/closures/registry.hpp"
#include "quicksand/coupling/particle_fluid.hpp"
#include "quicksand/scene/scene.hpp"

using namespace quicksand;

namespace {

// A periodic 8 x 8 mm column of 4 mm cells, 24 mm high, water entering at U through the bottom
// and leaving at the top; the particles held still.
std::string column_scene(const std::string& drag, const std::string& void_fraction) {
  return R"(
model = "cfd-dem"
[domain]
dimension = 3
length = [0.008, 0.008, 0.024]
periodic = ["x", "y"]
[mesh]
cells = [2, 2, 6]
[fluid]
density = 1000.0
viscosity = 1.0e-3
[[solids]]
diameter = 1.9e-3
density = 2650.0
restitution = 0.6
friction_angle = 30.0
[solids.dem]
youngs_modulus = 8.0e6
poisson_ratio = 0.3
friction_coefficient = 0.5
[closures]
drag = ")" + drag + R"("
contact = "hertz-mindlin"
eps_star = 0.4
[walls]
fluid = "free-slip"
solids = "free-slip"
[[boundaries]]
name = "inlet"
type = "velocity-inflow"
side = "z-"
velocity = 2.0e-3
[[boundaries]]
name = "outlet"
type = "pressure-outflow"
side = "z+"
pressure = 0.0
pressure_reference = "gauge"
[time]
end = 1.0
dt = 0.05
[numerics]
tolerance = 1.0e-9
linear_tolerance = 1.0e-10
max_outer_iterations = 200
[dem]
void_fraction = ")" + void_fraction + R"("
)";
}

struct Lattice {
  std::vector<Eigen::Vector3d> centre, velocity;
  std::vector<double> r;
  coupling::ParticleView view() const { return {{centre, r}, velocity}; }
};

// Eight spheres of diameter d in each 4 mm cell of the layers 4 .. 20 mm, at the centres of the
// cell's 2 mm octants: each wholly inside its cell, so every bed cell holds the same fraction.
Lattice bed_lattice(double d) {
  Lattice bed;
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) {
        bed.centre.emplace_back(1e-3 + 2e-3 * i, 1e-3 + 2e-3 * j, 5e-3 + 2e-3 * k);
        bed.r.push_back(0.5 * d);
      }
  bed.velocity.assign(bed.r.size(), Eigen::Vector3d::Zero());
  return bed;
}

}  // namespace

TEST_CASE("CFD-DEM fluid through a fixed lattice of particles: the pressure gradient is the drag law's", "[coupling][cfd-dem]") {
  // In the bed, eps_f u_f = U and the fluid's momentum balances -eps_f (dp/dz + rho_f g) against
  // the drag K u_f with K = n beta V_p / eps_s = beta (n V_p = eps_s per unit volume):
  // -(dp/dz + rho_f g) = beta U / eps_f^2, beta from the closure at eps_f, slip U / eps_f and d
  // (tfm-numerics section 8, the same balance the two-fluid model's fixed-bed test checks).
  const double d = 1.9e-3, U = 2.0e-3, rho_f = 1000.0, mu_f = 1.0e-3, g = 9.81;
  const double eps_s = 8.0 * M_PI / 6.0 * d * d * d / (4e-3 * 4e-3 * 4e-3), eps_f = 1.0 - eps_s;  // 0.449 solids
  for (const char* law : {"ergun", "di-felice", "syamlal-obrien"})
    for (const char* method : {"centroid", "divided"}) {
      CAPTURE(law, method);
      const scene::Scene s = scene::parse_scene(column_scene(law, method), "column.toml");
      coupling::ParticleFluid fluid(PETSC_COMM_WORLD, s);
      const Lattice bed = bed_lattice(d);
      // Deposit, step, and deposit again (the drag re-evaluated at the new fluid velocity), until
      // a step changes nothing: the steady state.
      int steps = 0;
      double last_gradient = 0, gradient = 0;
      for (; steps < 100; ++steps) {
        fluid.deposit(bed.view());
        const coupling::FluidStepReport r = fluid.advance(0.05);
        REQUIRE(r.converged);
        // Between the centres of the bed's second and third layers (cells k = 2 and 3).
        const std::size_t below = 2 * 4, above = 3 * 4;
        gradient = (fluid.pressure(below) - fluid.pressure(above)) / 4e-3;
        if (steps > 0 && std::abs(gradient - last_gradient) < 1e-10 * std::abs(gradient)) break;
        last_gradient = gradient;
      }
      REQUIRE(steps < 100);
      CHECK(fluid.solid_fraction()[2 * 4] == Approx(eps_s).epsilon(1e-12));
      const double beta = closures::make_drag(law)->beta({eps_f, eps_s, U / eps_f, d, rho_f, mu_f});
      CHECK(fluid.drag_coefficient()[2 * 4] == Approx(beta).epsilon(1e-6));
      CHECK(gradient == Approx(beta * U / (eps_f * eps_f) + rho_f * g).epsilon(1e-6));
      // Each particle feels the drag beta V_p / eps_s (u_f - 0) with u_f = U / eps_f, and the
      // pressure gradient's -V_p dp/dz (buoyancy and the seepage force's pressure part).
      std::vector<Eigen::Vector3d> force(bed.r.size());
      fluid.forces(bed.view(), force);
      const std::size_t middle = 4 * 16 + 5;  // a particle in a bed cell of layer k = 2
      const double volume = M_PI / 6.0 * d * d * d;
      const double drag = beta * volume / eps_s * U / eps_f;
      CHECK(force[middle].z() == Approx(drag + volume * (beta * U / (eps_f * eps_f) + rho_f * g)).epsilon(1e-5));
      CHECK(std::abs(force[middle].x()) < 1e-9 * force[middle].z());
    }
}
