// CFD-DEM: the DEM engine moving through the shared fluid solver.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <numbers>
#include <optional>

#include "quicksand/closures/registry.hpp"
#include "quicksand/coupling/cfd_dem.hpp"
#include "quicksand/dem/from_scene.hpp"
#include "quicksand/dem/packing.hpp"
#include "quicksand/scene/scene.hpp"

#include "column_scene.hpp"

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
    coupling_test::Column box;  // closed: walls top and bottom
    box.width = 0.016;
    box.height = 0.016;
    box.diameter = d;
    box.viscosity = mu_f;
    box.drag = law;
    box.void_fraction = "centroid";
    box.tolerance = 1e-8;
    const scene::Scene s = scene::parse_scene(coupling_test::column_scene(box), "settling.toml");
    dem::DemSettings settings = dem::dem_settings(s);  // walls top and bottom, periodic across, gravity
    settings.energy_budget = true;
    dem::Particles particles;
    // In the middle of cell (0, 0, 2), well clear of its faces as it falls 1.4 mm.
    particles.add_sphere(dem::Vector3(0.002, 0.002, 0.0115), 0.5 * d, rho_s, 0);
    coupling::CfdDem run(PETSC_COMM_WORLD, s, settings, particles);
    const long dem_steps = std::lround(5e-4 / run.dem().time_step());  // fluid steps of about 0.5 ms
    std::optional<dem::EnergyBudget> at_terminal;
    double kinetic_at_terminal = 0.0;
    for (int step = 0; step < 60; ++step) {
      const coupling::FluidStepReport r = run.advance(dem_steps);
      INFO("step " << step << ": " << r.failure << ", momentum " << r.momentum_residual << ", continuity " << r.continuity_residual);
      REQUIRE(r.converged);
      if (step == 39) {
        at_terminal = run.dem().energy_budget();
        kinetic_at_terminal = run.dem().translational_kinetic_energy();
      }
    }
    // Near its terminal velocity the fluid's force carries the sphere's weight: over the last 10 ms
    // its work is minus gravity's, within the 1% the speed still gains (the 2% of the slip below).
    // Without contacts the two works are all there is to the kinetic energy's change, which the
    // budget's half-kick sums give to round-off (of the works, 300 times the change).
    const dem::EnergyBudget end = run.dem().energy_budget();
    const double fluid = end.external_work - at_terminal->external_work, gravity = end.gravity_work - at_terminal->gravity_work;
    CHECK(fluid / gravity == Approx(-1.0).epsilon(0.01));
    CHECK((fluid + gravity) / (run.dem().translational_kinetic_energy() - kinetic_at_terminal) == Approx(1.0).epsilon(1e-9));
    CHECK(std::abs(end.residual(run.dem().mechanical_energy())) / end.gravity_work < 1e-12);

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

namespace {

// The column of column_scene.hpp, 32 mm high, with a bed of 1.5 mm quartz spheres on its floor;
// water enters through the floor at the superficial velocity U (the floor holds the sand: the
// DEM's walls are the box's sides) and leaves at the top.
std::string seepage_column(double U) {
  coupling_test::Column column;
  column.height = 0.032;
  column.diameter = 1.5e-3;
  column.restitution = 0.3;
  column.inflow = U;
  column.tolerance = 1e-6;
  column.linear_tolerance = 1e-8;
  return coupling_test::column_scene(column);
}

}  // namespace

TEST_CASE("upward seepage through a free bed of particles: it lifts off at Terzaghi's critical gradient", "[coupling][cfd-dem]") {
  // Terzaghi (seed 002 eq. 15): a bed lifts off when the seepage gradient across it reaches
  // i_c = (G_s - 1)(1 - n), when the excess pressure drop carries its buoyant weight. Water is
  // let in at superficial velocities below and above the one the drag law gives for i_c at the
  // bed's porosity. Below, the bed must rest and the gradient stay below i_c; above, it must
  // lift, and a lifting (fluidized) bed's gradient is i_c itself: its weight is all the drop
  // can carry. The gradient is the excess pressure drop from the floor to the clear water,
  // averaged over the second half of each run (the particles' small motions make the pore
  // pressure of a packed bed fluctuate from one fluid step to the next), over rho_f g and the
  // bed's height at rest.
  const double rho_f = 1000.0, rho_s = 2650.0, g = 9.81, d = 1.5e-3, mu_f = 1.0e-3;
  // The packing: spheres inserted loosely over 24 mm and settled under their buoyant weight
  // (the DEM alone, with g (1 - rho_f / rho_s)) onto the floor.
  const scene::Scene at_rest = scene::parse_scene(seepage_column(0.0), "column.toml");
  dem::DemSettings settling = dem::dem_settings(at_rest);
  settling.gravity = dem::Vector3(0.0, 0.0, -g * (1.0 - rho_f / rho_s));
  dem::Particles bed = dem::insert_random(settling.domain, {dem::Vector3(0, 0, 0), dem::Vector3(8e-3, 8e-3, 24e-3)},
                                          dem::SizeSampler::single(d), rho_s, 0, 0.3, 11);
  {
    dem::DemEngine engine(settling, bed);
    const double weight = bed.mass.front() * g * d;
    REQUIRE(dem::settle(engine, 1e-4 * weight * static_cast<double>(bed.size()), 0.5));
    bed = engine.particles();
  }
  // The bed's height: the mean top of its highest tenth of spheres.
  auto top_of = [](const dem::Particles& p) {
    std::vector<double> tops;
    for (std::size_t i = 0; i < p.size(); ++i) tops.push_back(p.position[i].z() + p.radius[i]);
    std::sort(tops.begin(), tops.end());
    const std::size_t count = tops.size() / 10;
    return std::accumulate(tops.end() - static_cast<std::ptrdiff_t>(count), tops.end(), 0.0) / static_cast<double>(count);
  };
  const double height = top_of(bed);
  double solids_volume = 0;
  for (double r : bed.radius) solids_volume += 4.0 / 3.0 * M_PI * r * r * r;
  const double porosity = 1.0 - solids_volume / (8e-3 * 8e-3 * height);
  const double critical = (rho_s / rho_f - 1.0) * (1.0 - porosity);
  // The superficial velocity whose drag-law gradient beta U / eps_f^2 / (rho_f g) is i.
  const auto drag = closures::make_drag("di-felice");
  auto velocity_for = [&](double i) {
    double low = 0.0, high = 1.0;
    for (int k = 0; k < 200; ++k) {
      const double U = 0.5 * (low + high);
      const double beta = drag->beta({porosity, 1.0 - porosity, U / porosity, d, rho_f, mu_f});
      (beta * U / (porosity * porosity) / (rho_f * g) > i ? high : low) = U;
    }
    return 0.5 * (low + high);
  };
  CAPTURE(bed.size(), height, porosity, critical);
  for (const double factor : {0.8, 1.5}) {
    const scene::Scene s = scene::parse_scene(seepage_column(velocity_for(factor * critical)), "column.toml");
    coupling::CfdDem run(PETSC_COMM_WORLD, s, dem::dem_settings(s), bed);
    const long dem_steps = std::lround(5e-4 / run.dem().time_step());  // fluid steps of about 0.5 ms
    // The excess pressure at the floor (extrapolated from the two lowest layers' centres) less
    // that in the clear water (layer 6).
    auto excess = [&](std::size_t layer) { return run.fluid().pressure(4 * layer) + rho_f * g * (4e-3 * static_cast<double>(layer) + 2e-3); };
    double drop = 0;
    int samples = 0;
    for (int step = 0; step < 200; ++step) {  // 0.1 s
      REQUIRE(run.advance(dem_steps).converged);
      if (step < 100) continue;
      drop += (1.5 * excess(0) - 0.5 * excess(1)) - excess(6);
      ++samples;
    }
    const double gradient = drop / samples / (rho_f * g * height);
    const double heave = top_of(run.dem().particles()) - height;
    CAPTURE(factor, gradient, heave);
    if (factor < 1.0) {
      CHECK(heave < 0.02 * d);          // at rest: it settles a little further, no more
      CHECK(gradient < 0.9 * critical);  // 0.74 i_c here
    } else {
      CHECK(heave > 0.2 * d);  // lifting: 0.3 d in 0.1 s here
      CHECK(gradient == Approx(critical).epsilon(0.1));  // 0.1% here
    }
  }
}
