// CFD-DEM: the DEM engine moving through the shared fluid solver.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "quicksand/closures/registry.hpp"
#include "quicksand/coupling/cfd_dem.hpp"
#include "quicksand/scene/scene.hpp"

using namespace quicksand;

TEST_CASE("one sphere settling in still fluid reaches its drag law's terminal velocity", "[coupling][cfd-dem]") {
  // A 1 mm quartz sphere in a closed box of a viscous liquid (mu = 0.05 Pa s, so that it
  // reaches its terminal speed within a few millimetres), periodic across, walls top and bottom.
  // At the terminal slip s the drag K(s) s = beta V / eps_s s carries the buoyant weight
  // (rho_s - rho_f) V g, with beta from the scene's drag law at the fluid fraction of the
  // sphere's cell; s is found here by bisection on that balance, independently of the run.
  const double d = 1e-3, rho_s = 2650.0, rho_f = 1000.0, mu_f = 0.05, g = 9.81;
  for (const char* law : {"di-felice", "syamlal-obrien"}) {
    CAPTURE(law);
    const scene::Scene s = scene::parse_scene(std::string(R"(
model = "cfd-dem"
[domain]
dimension = 3
length = [0.016, 0.016, 0.016]
periodic = ["x", "y"]
[mesh]
cells = [4, 4, 4]
[fluid]
density = 1000.0
viscosity = 0.05
[[solids]]
diameter = 1.0e-3
density = 2650.0
restitution = 0.6
friction_angle = 30.0
[solids.dem]
youngs_modulus = 8.0e6
poisson_ratio = 0.3
friction_coefficient = 0.5
[closures]
drag = ")") + law + R"("
contact = "hertz-mindlin"
eps_star = 0.4
[walls]
fluid = "free-slip"
solids = "free-slip"
[time]
end = 1.0
dt = 1.0e-3
[numerics]
tolerance = 1.0e-8
linear_tolerance = 1.0e-10
max_outer_iterations = 100
[dem]
void_fraction = "centroid"
)",
                                              "settling.toml");
    dem::DemSettings settings;
    settings.contact_law = dem::ContactLaw::hertz_mindlin;
    dem::Material sand;
    sand.density = rho_s;
    sand.youngs_modulus = 8e6;
    sand.poisson_ratio = 0.3;
    sand.friction = 0.5;
    sand.restitution = 0.6;
    settings.materials = {sand};
    settings.wall_material = sand;
    settings.domain.origin = dem::Vector3::Zero();
    settings.domain.length = dem::Vector3(0.016, 0.016, 0.016);
    settings.domain.periodic = {true, true, false};
    settings.walls = {dem::PlaneWall{2, false, 0.0, 0.0}, dem::PlaneWall{2, true, 0.016, 0.0}};
    settings.gravity = dem::Vector3(0.0, 0.0, -g);
    dem::Particles particles;
    // In the middle of cell (0, 0, 2), well clear of its faces as it falls 1.4 mm.
    particles.add_sphere(dem::Vector3(0.002, 0.002, 0.0115), 0.5 * d, rho_s, 0);
    coupling::CfdDem run(PETSC_COMM_WORLD, s, settings, particles);
    const long dem_steps = std::lround(5e-4 / run.dem().time_step());  // fluid steps of about 0.5 ms
    for (int step = 0; step < 60; ++step) {
      const coupling::FluidStepReport r = run.advance(dem_steps);
      INFO("step " << step << ": " << r.failure << ", momentum " << r.momentum_residual << ", continuity " << r.continuity_residual);
      REQUIRE(r.converged);
    }

    const dem::Particles& p = run.dem().particles();
    const double eps_f = 1.0 - std::numbers::pi / 6.0 * d * d * d / (4e-3 * 4e-3 * 4e-3);
    const auto drag = closures::make_drag(law);
    const double volume = std::numbers::pi / 6.0 * d * d * d;
    auto excess = [&](double slip) {
      return drag->beta({eps_f, 1.0 - eps_f, slip, d, rho_f, mu_f}) * volume / (1.0 - eps_f) * slip - (rho_s - rho_f) * volume * g;
    };
    double low = 0.0, high = 1.0;
    for (int i = 0; i < 200; ++i) (excess(0.5 * (low + high)) > 0 ? high : low) = 0.5 * (low + high);
    const double terminal = 0.5 * (low + high);
    // The slip the drag law sees: the fluid velocity of the sphere's cell less the sphere's.
    const std::size_t cell = run.fluid().layout().cell_of({p.position[0].x(), p.position[0].y(), p.position[0].z()});
    const double slip = run.fluid().fluid_velocity(cell)[2] - p.velocity[0].z();
    CAPTURE(terminal, slip, p.velocity[0].z(), p.position[0].z());
    CHECK(slip == Approx(terminal).epsilon(0.02));
    CHECK(p.position[0].z() > 0.010);  // still in its cell (the deposit's fraction held)
  }
}
