// The CFD-DEM fluid: particles deposited into the two-fluid model's fluid solver.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "quicksand/closures/registry.hpp"
#include "quicksand/coupling/particle_fluid.hpp"
#include "quicksand/dem/packing.hpp"
#include "quicksand/scene/scene.hpp"

#include "column_scene.hpp"

using namespace quicksand;

namespace {

// The column of column_scene.hpp, 24 mm high, water entering at U = 2 mm/s through the floor;
// the particles held still.
std::string column_scene(const std::string& drag, const std::string& void_fraction) {
  coupling_test::Column column;
  column.drag = drag;
  column.void_fraction = void_fraction;
  column.inflow = 2.0e-3;
  return coupling_test::column_scene(column);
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
    for (const char* method : {"centroid", "divided", "smooth"}) {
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

TEST_CASE("CFD-DEM fluid through a fixed lattice of discs: the drag law's gradient at the discs' area fraction", "[coupling][cfd-dem][discs]") {
  // The same balance in a slab one 4 mm cell thick (dem.grain_shape = "disc"): four discs of
  // diameter d across it in each 4 x 4 mm cell of the layers 4 .. 20 mm, at the centres of the
  // cell's quadrants. A disc's volume is pi r^2 T, so a cell's solids fraction is its discs' area
  // fraction, 4 pi r^2 / (4 mm)^2 = 0.503, whatever T.
  const double d = 1.6e-3, U = 2.0e-3, rho_f = 1000.0, mu_f = 1.0e-3, g = 9.81, T = 4e-3;
  const double eps_s = 4.0 * M_PI / 4.0 * d * d / (4e-3 * 4e-3), eps_f = 1.0 - eps_s;
  coupling_test::Column column;
  column.drag = "ergun";
  column.void_fraction = "centroid";
  column.inflow = U;
  column.discs = true;
  const scene::Scene s = scene::parse_scene(coupling_test::column_scene(column), "column.toml");
  coupling::ParticleFluid fluid(PETSC_COMM_WORLD, s);
  Lattice bed;
  for (int k = 0; k < 8; ++k)
    for (int i = 0; i < 4; ++i) {
      bed.centre.emplace_back(1e-3 + 2e-3 * i, 0.5 * T, 5e-3 + 2e-3 * k);
      bed.r.push_back(0.5 * d);
    }
  bed.velocity.assign(bed.r.size(), Eigen::Vector3d::Zero());
  int steps = 0;
  double last_gradient = 0, gradient = 0;
  // Cells are numbered x first: 2 a layer.
  const std::size_t below = 2 * 2, above = 3 * 2;
  for (; steps < 100; ++steps) {
    fluid.deposit(bed.view());
    REQUIRE(fluid.advance(0.05).converged);
    gradient = (fluid.pressure(below) - fluid.pressure(above)) / 4e-3;
    if (steps > 0 && std::abs(gradient - last_gradient) < 1e-10 * std::abs(gradient)) break;
    last_gradient = gradient;
  }
  REQUIRE(steps < 100);
  CHECK(fluid.solid_fraction()[below] == Approx(eps_s).epsilon(1e-12));
  const double beta = closures::make_drag("ergun")->beta({eps_f, eps_s, U / eps_f, d, rho_f, mu_f});
  CHECK(gradient == Approx(beta * U / (eps_f * eps_f) + rho_f * g).epsilon(1e-6));
  // A disc feels the drag beta V_p / eps_s u_f and -V_p dp/dz, with V_p = pi r^2 T, dp/dz at its
  // cell's centre the central difference over layers 1 and 3.
  std::vector<Eigen::Vector3d> force(bed.r.size());
  fluid.forces(bed.view(), force);
  const std::size_t middle = 4 * 2 + 1;  // a disc in layer k = 2
  const double volume = M_PI * 0.25 * d * d * T;
  const double central_gradient = (fluid.pressure(1 * 2) - fluid.pressure(3 * 2)) / 8e-3;
  CHECK(force[middle].z() == Approx(beta * volume / eps_s * U / eps_f + volume * central_gradient).epsilon(1e-9));
  // Layer 1's pressure holds the entrance's change of momentum flux, of order rho_f (U / eps_f)^2
  // = 0.016 Pa against the 80 Pa between the centres of layers 1 and 3: 2e-4 at most (2.8e-5 here).
  CHECK(central_gradient == Approx(beta * U / (eps_f * eps_f) + rho_f * g).epsilon(2e-4));
  CHECK(force[middle].y() == 0.0);
}

TEST_CASE("CFD-DEM fluid through a random packing: the pressure drop is the two-fluid model's at the bed's mean fraction", "[coupling][cfd-dem]") {
  // The same column, its bed now 0.5 mm spheres inserted at random (no overlap) to a solids
  // fraction of 0.3 between 4 and 20 mm (cells of 8 diameters). The two-fluid model of this
  // scene, a uniform bed at that fraction, has the drag law's gradient beta U / eps_f^2 (its
  // fixed-bed test checks that to 1e-8). The particles' cells hold fractions that scatter about
  // the mean (0.29 to 0.31 here), and the drag is convex in the fraction, so the bed's excess
  // pressure drop is a little above the uniform bed's: 0.8% (centroid), 1.2% (divided and smooth) here;
  // with 1 mm spheres (cells of 4 diameters, fractions 0.26 to 0.34) it is 3.7 to 4.7%. The
  // 2% agreement asked of the two engines holds where the cells hold enough particles.
  const double d = 0.5e-3, U = 2.0e-3, rho_f = 1000.0, mu_f = 1.0e-3, g = 9.81, fraction = 0.3;
  for (const char* method : {"centroid", "divided", "smooth"}) {
    CAPTURE(method);
    const scene::Scene s = scene::parse_scene(column_scene("syamlal-obrien", method), "column.toml");
    dem::Domain domain;
    domain.origin = dem::Vector3::Zero();
    domain.length = dem::Vector3(0.008, 0.008, 0.024);
    domain.periodic = {true, true, false};
    const dem::Particles bed = dem::insert_random(domain, {dem::Vector3(0, 0, 4e-3), dem::Vector3(8e-3, 8e-3, 20e-3)},
                                                  dem::SizeSampler::single(d), 2650.0, 0, fraction, 7);
    const std::vector<Eigen::Vector3d> at_rest(bed.size(), Eigen::Vector3d::Zero());
    const coupling::ParticleView view{{bed.position, bed.radius}, at_rest};
    coupling::ParticleFluid fluid(PETSC_COMM_WORLD, s);
    double mean_fraction = 0;
    for (int step = 0; step < 40; ++step) {
      fluid.deposit(view);
      REQUIRE(fluid.advance(0.05).converged);
    }
    for (std::size_t c = 4; c < 20; ++c) mean_fraction += fluid.solid_fraction()[c] / 16.0;
    // From the centre of the bed's first layer to that of its last, both wholly in the bed.
    const double drop = 0.25 * ((fluid.pressure(4) + fluid.pressure(5) + fluid.pressure(6) + fluid.pressure(7)) -
                                (fluid.pressure(16) + fluid.pressure(17) + fluid.pressure(18) + fluid.pressure(19))) / 12e-3;
    const double eps_f = 1.0 - mean_fraction;
    const double beta = closures::make_drag("syamlal-obrien")->beta({eps_f, mean_fraction, U / eps_f, d, rho_f, mu_f});
    const double two_fluid = beta * U / (eps_f * eps_f) + rho_f * g;
    CAPTURE(mean_fraction, drop, two_fluid);
    CHECK(mean_fraction == Approx(fraction).epsilon(0.01));
    CHECK(drop - rho_f * g == Approx(two_fluid - rho_f * g).epsilon(0.02));
  }
}
