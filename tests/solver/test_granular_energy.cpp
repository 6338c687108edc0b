// The transported granular temperature (closures.granular_temperature = "pde"): the granular
// energy equation against its solutions in two limits, homogeneous cooling and steady uniform
// shear, and its bookkeeping.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "quicksand/closures/registry.hpp"
#include "quicksand/fluid/field_view.hpp"
#include "quicksand/scene/scene.hpp"
#include "quicksand/tfm/two_fluid_model.hpp"
#include "../support/coupling_option.hpp"

using namespace quicksand;

namespace {

// Grains of 1 mm at eps_s = 0.3 in a gas, at rest, Theta0 = 1e-2 m2/s2, in a box periodic both
// ways: nothing moves, and each cell's Theta cools alike. Gravity of 1e-6 m/s2 along x gives the
// momentum residual its scale (it is measured against the phases' weight; a box at rest without
// gravity has none, and its round-off reads as a residual of order one); the mixture falls along
// the periodic x, uniformly, at a terminal slip of about 3e-6 m/s, which leaves beta as at rest.
// `solids` phases of that sand share the 0.3 evenly (two: 0.15 each, which a mixture's g0 sees as
// the one phase's), with `radial_distribution`'s g0.
std::string cooling_box(int solids, const std::string& radial_distribution) {
  std::string text = R"(
[domain]
dimension = 2
length = [0.004, 0.004]
gravity = [1.0e-6, 0.0]
periodic = ["x", "y"]
[mesh]
cells = [2, 2]
[fluid]
density = 1.2
viscosity = 1.8e-5
)";
  std::string fractions, temperatures;
  for (int m = 0; m < solids; ++m) {
    text += "[[solids]]\nname = \"grain " + std::to_string(m + 1) +
            "\"\ndiameter = 1.0e-3\ndensity = 2500.0\nrestitution = 0.9\nfriction_angle = 30.0\n";
    fractions += (m ? ", " : "") + std::to_string(0.3 / solids);
    temperatures += std::string(m ? ", " : "") + "1.0e-2";
  }
  return text + R"([closures]
drag = "syamlal-obrien"
radial_distribution = ")" + radial_distribution + R"("
eps_star = 0.36
granular_temperature = "pde"
[initial]
bed_state = "as-filled"
[[initial.regions]]
min = [0.0, 0.0]
max = [0.004, 0.004]
eps_s = [)" + fractions + "]\ntheta = [" + temperatures + R"(]
[time]
end = 1.0
dt = 1.0e-4
[numerics]
tolerance = 1.0e-6
linear_tolerance = 1.0e-10
max_outer_iterations = 50
)";
}

double largest(Vec v) {
  PetscReal value = 0;
  VecMax(v, nullptr, &value);
  return value;
}
double smallest_solid_theta(const tfm::TwoFluidModel& model) {
  FieldView theta(model.grid().phase_dm(), model.granular_temperature(), false);
  double low = 1e300;
  for_each_owned(model.grid(), [&](const GridIndex& c) {
    if (model.grid().is_cell(c)) low = std::min(low, theta(c, 1));
  });
  double global = 0;
  MPI_Allreduce(&low, &global, 1, MPI_DOUBLE, MPI_MIN, model.grid().comm());
  return global;
}

}  // namespace

TEST_CASE("homogeneous cooling: the transported granular temperature decays as the exact solution of its equation", "[tfm][verification][granular-energy]") {
  const scene::Scene s = testing::parse_test_scene(cooling_box(1, "carnahan-starling"), "cooling.toml");
  tfm::TwoFluidModel model(PETSC_COMM_WORLD, s);
  // At rest and uniform, the equation is 3/2 rho eps dTheta/dt = -G Theta^1.5 - 3 beta Theta
  // (collisional and drag dissipation). With x = sqrt(Theta), a = G / (3 rho eps), b = beta /
  // (rho eps): dx/dt = -a x^2 - b x, whose solution is x = b / ((b / x0 + a) e^(b t) - a); for b ->
  // 0, Haff's law Theta0 / (1 + t / t0)^2 with t0 = 1 / (a sqrt(Theta0)). G and beta from the
  // scene's own closures at eps_s = 0.3, zero slip.
  const double eps = 0.3, rho = 2500.0, theta0 = 1e-2, d = 1e-3, e = 0.9;
  const auto& k = s.closures;
  const auto kinetic = closures::make_kinetic_theory(k.kinetic_theory.model, k.kinetic_theory.parameters);
  const auto radial = closures::make_radial_distribution(k.radial_distribution.model, k.radial_distribution.parameters);
  const auto drag = closures::make_drag(k.drag.model, k.drag.parameters);
  const double fractions[1] = {eps}, diameters[1] = {d};
  const double g0 = radial->g0(fractions, diameters, k.eps_star, 0, 0);
  const double G = kinetic->coefficients({eps, 1.0, d, rho, e, g0}).gamma;
  const double beta = drag->beta({1.0 - eps, eps, 0.0, d, 1.2, 1.8e-5});
  const double a = G / (3.0 * rho * eps), b = beta / (rho * eps), x0 = std::sqrt(theta0);
  auto exact = [&](double t) {
    const double x = b / ((b / x0 + a) * std::exp(b * t) - a);
    return x * x;
  };
  const double t0 = 1.0 / (a * x0);
  CAPTURE(G, beta, t0);
  // The drag's share of the dissipation at the start: small, but above the 1% asked, so the
  // reference keeps it.
  CHECK(3.0 * beta / (G * x0) > 0.01);
  // Implicit Euler: each step errs by about (dt r)^2 / 2 of Theta, r = a x + b the relative
  // cooling rate, and the errors add to about (dt r / 2) t r of it over t: with dt = t0 / 1000 and
  // t = 2 t0 (Theta falls to a ninth), about 0.3% at the end. The outer iteration converges the
  // lagged sqrt(Theta) of the dissipation to 1e-5 of Theta (10 x the tolerance).
  const double dt = t0 / 1000.0;
  double t = 0, worst = 0;
  for (int step = 1; step <= 2000; ++step) {
    const tfm::StepReport r = model.advance(dt);
    INFO("step " << step << ": " << r.failure);
    REQUIRE(r.converged);
    t += dt;
    if (step % 250 == 0) {
      const double found = largest(model.granular_temperature());
      CAPTURE(step, t, found, exact(t));
      CHECK(found == Approx(exact(t)).epsilon(0.01));
      CHECK(smallest_solid_theta(model) == Approx(found).epsilon(1e-9));  // every cell alike
      worst = std::max(worst, std::abs(found / exact(t) - 1.0));
    }
  }
  CAPTURE(worst);
  CHECK(exact(t) < theta0 / 8.0);  // it did cool
  CHECK(worst < 0.005);
}

namespace {

double theta_of(const tfm::TwoFluidModel& model, int phase) {
  FieldView theta(model.grid().phase_dm(), model.granular_temperature(), false);
  double found = 0;
  for_each_owned(model.grid(), [&](const GridIndex& c) {
    if (model.grid().is_cell(c)) found = std::max(found, theta(c, phase));
  });
  double global = 0;
  MPI_Allreduce(&found, &global, 1, MPI_DOUBLE, MPI_MAX, model.grid().comm());
  return global;
}

}  // namespace

TEST_CASE("homogeneous cooling: two solid phases of one sand cool as the one phase they split", "[tfm][verification][granular-energy][polydisperse]") {
  // A grain collides with the grains of every phase, so each phase of an even split dissipates as
  // the whole (MFiX's sum of eps_l g0_ll); with only its own eps_m g0_mm it would cool at half the
  // rate, its Theta 44% above the whole's when that has fallen to a ninth. Both runs solve the
  // same equations, so they agree to the outer iteration's convergence of Theta (10 x the
  // tolerance 1e-6 of it); 1e-4 leaves room for the steps' accumulation of it.
  tfm::TwoFluidModel one(PETSC_COMM_WORLD, testing::parse_test_scene(cooling_box(1, "lebowitz"), "one.toml"));
  tfm::TwoFluidModel two(PETSC_COMM_WORLD, testing::parse_test_scene(cooling_box(2, "lebowitz"), "two.toml"));
  const double dt = 5e-5;  // the one phase's t0 is about 0.05 s (the test above): 1,000 steps to 2 t0
  double worst = 0;
  for (int step = 1; step <= 2000; ++step) {
    for (tfm::TwoFluidModel* model : {&one, &two}) {
      const tfm::StepReport r = model->advance(dt);
      INFO("step " << step << ": " << r.failure);
      REQUIRE(r.converged);
    }
    if (step % 250 == 0) {
      const double whole = theta_of(one, 1);
      CAPTURE(step, whole, theta_of(two, 1), theta_of(two, 2));
      CHECK(theta_of(two, 1) == Approx(whole).epsilon(1e-4));
      CHECK(theta_of(two, 2) == Approx(whole).epsilon(1e-4));
      worst = std::max(worst, std::abs(theta_of(two, 1) / whole - 1.0));
    }
  }
  CAPTURE(worst);
  CHECK(theta_of(one, 1) < 1e-2 / 8.0);  // it did cool
}

namespace {

// A uniform bed of 5 mm grains at eps_s = 0.5 in a gas, 0.2 m deep between walls, periodic
// along x; the solids and the gas given the same simple shear u_x = rate (y - 0.1 m).
std::string shear_column(const std::string& granular_temperature) {
  return R"(
[domain]
dimension = 2
length = [0.01, 0.2]
gravity = [0.0, 0.0]
periodic = ["x"]
[mesh]
cells = [2, 100]
[fluid]
density = 1.2
viscosity = 1.8e-5
[[solids]]
diameter = 5.0e-3
density = 2600.0
restitution = 0.8
friction_angle = 30.0
[closures]
drag = "syamlal-obrien"
eps_star = 0.36
granular_temperature = ")" + granular_temperature + R"("
[initial]
bed_state = "as-filled"
[[initial.regions]]
min = [0.0, 0.0]
max = [0.01, 0.2]
eps_s = [0.5]
[time]
end = 1.0
dt = 1.0e-3
[numerics]
linear_tolerance = 1.0e-12
)";
}

void impose_shear(tfm::TwoFluidModel& model, double rate) {
  const auto& grid = model.grid();
  FieldView u(grid.phase_dm(), model.state().velocity[0], false, true);
  for_each_owned(grid, [&](const GridIndex& g) {
    const double y = grid.centre(1, g[1]);
    for (int m = 0; m < grid.phases(); ++m) u(g, m) = rate * (y - 0.1);
  });
}

double theta_at_mid_height(const tfm::TwoFluidModel& model) {
  const auto& grid = model.grid();
  FieldView theta(grid.phase_dm(), model.granular_temperature(), false);
  double found = 0;
  for_each_owned(grid, [&](const GridIndex& c) {
    if (grid.is_cell(c) && c[1] - grid.first_cell(1) == 50 && c[0] == grid.first_cell(0)) found = theta(c, 1);
  });
  double global = 0;
  MPI_Allreduce(&found, &global, 1, MPI_DOUBLE, MPI_MAX, grid.comm());
  return global;
}

}  // namespace

TEST_CASE("steady uniform shear: the transported granular temperature settles at the algebraic closure's", "[granular-energy][verification]") {
  // Steady and uniform, the equation keeps only production = dissipation, the algebraic closure's
  // balance (its local-equilibrium limit), plus the gas's drag dissipation 3 beta Theta, which
  // the algebraic closure leaves out: with a gas at zero slip it is 0.27% of the collisional
  // dissipation here (checked below), and lowers Theta by about as much. Near the walls the mirrored velocities give another shear
  // rate, and conduction carries that a few conduction lengths sqrt(kappa / (G sqrt(Theta))) ~ 5
  // mm into the bed; mid-height is 100 mm from either wall.
  const double rate = 10.0;  // [1/s]
  tfm::TwoFluidModel algebraic(PETSC_COMM_WORLD, scene::parse_scene(shear_column("algebraic"), "algebraic.toml"));
  impose_shear(algebraic, rate);
  algebraic.update_coefficients();
  const double expected = theta_at_mid_height(algebraic);

  tfm::TwoFluidModel transported(PETSC_COMM_WORLD, scene::parse_scene(shear_column("pde"), "pde.toml"));
  impose_shear(transported, rate);
  // Pseudo-time steps of the equation alone, the coefficients updated after each, until Theta
  // stops changing: from the floor, sqrt(Theta) grows about linearly at first (the production is
  // ~ sqrt(Theta)), then settles.
  double previous = 0, found = 0;
  int steps = 0;
  for (; steps < 400; ++steps) {
    transported.update_coefficients();
    transported.step_granular_energy(0.05);
    found = theta_at_mid_height(transported);
    if (steps > 10 && std::abs(found - previous) < 1e-9 * found) break;
    previous = found;
  }
  CAPTURE(expected, found, steps);
  REQUIRE(steps < 400);
  REQUIRE(expected > 1e-6);
  CHECK(found == Approx(expected).epsilon(0.01));
  // The drag's share: 3 beta / (G sqrt(Theta)).
  const auto& k = scene::parse_scene(shear_column("pde"), "pde.toml").closures;
  const auto drag = closures::make_drag(k.drag.model, k.drag.parameters);
  const double beta = drag->beta({0.5, 0.5, 0.0, 5e-3, 1.2, 1.8e-5});
  const auto kinetic = closures::make_kinetic_theory(k.kinetic_theory.model, k.kinetic_theory.parameters);
  const auto radial = closures::make_radial_distribution(k.radial_distribution.model, k.radial_distribution.parameters);
  const double fractions[1] = {0.5}, diameters[1] = {5e-3};
  const double G = kinetic->coefficients({0.5, 1.0, 5e-3, 2600.0, 0.8, radial->g0(fractions, diameters, k.eps_star, 0, 0)}).gamma;
  CHECK(3.0 * beta / (G * std::sqrt(expected)) < 0.005);
}

TEST_CASE("the granular energy equation conserves energy: accumulation = sources - sinks - outflow", "[granular-energy][verification]") {
  // A sheared column whose fraction varies with height, the gas still (so the drag dissipates
  // too): one implicit step from a nonuniform Theta. Convection and conduction only move energy
  // between cells, so the sums over the cells balance to the linear solve (1e-12).
  scene::Scene s = scene::parse_scene(shear_column("pde"), "pde.toml");
  tfm::TwoFluidModel model(PETSC_COMM_WORLD, s);
  const auto& grid = model.grid();
  {
    FieldView u(grid.phase_dm(), model.state().velocity[0], false, true);
    FieldView v(grid.phase_dm(), model.state().velocity[1], false, true);
    FieldView eps(grid.phase_dm(), model.state().fractions, false, true);
    FieldView theta(grid.phase_dm(), model.granular_temperature(), false, true);
    for_each_owned(grid, [&](const GridIndex& g) {
      const double y = grid.centre(1, g[1]);
      u(g, 1) = 3.0 * std::sin(30.0 * y);
      // Upward through the interior faces, none through the walls.
      v(g, 1) = g[1] < grid.last_cell(1) && g[1] >= grid.first_cell(1) ? 0.2 * std::sin(15.7 * y) : 0.0;
      if (grid.is_cell(g)) {
        eps(g, 1) = 0.3 + 0.2 * y / 0.2;
        eps(g, 0) = 1.0 - eps(g, 1);
        theta(g, 1) = 1e-3 * (1.0 + y / 0.2);
      }
    });
  }
  model.update_coefficients();
  const tfm::TwoFluidModel::GranularEnergyBudget budget = model.step_granular_energy(1e-3);
  CAPTURE(budget.accumulation, budget.sources, budget.sinks, budget.outflow);
  CHECK(budget.sources > 0.0);
  CHECK(budget.sinks > 0.0);
  CHECK(budget.outflow == Approx(0.0).margin(1e-12 * budget.sources));  // walls: nothing leaves
  CHECK(budget.accumulation == Approx(budget.sources - budget.sinks - budget.outflow).epsilon(1e-9).margin(1e-9 * budget.sources));
}

TEST_CASE("the transported granular temperature on several MPI ranks matches the serial run", "[tfm][mpi][granular-energy]") {
  // The sheared column of the bookkeeping case, stepped in pseudo-time on all ranks and on each
  // rank alone: the fields agree to the linear solve.
  const scene::Scene s = scene::parse_scene(shear_column("pde"), "pde.toml");
  tfm::TwoFluidModel parallel(PETSC_COMM_WORLD, s), serial(PETSC_COMM_SELF, s);
  for (auto* model : {&parallel, &serial}) {
    impose_shear(*model, 10.0);
    for (int step = 0; step < 20; ++step) {
      model->update_coefficients();
      model->step_granular_energy(0.05);
    }
  }
  auto norm = [](Vec v) {
    PetscReal value = 0;
    VecNorm(v, NORM_2, &value);
    return value;
  };
  CHECK(norm(parallel.granular_temperature()) == Approx(norm(serial.granular_temperature())).epsilon(1e-9));
  CHECK(theta_at_mid_height(parallel) == Approx(theta_at_mid_height(serial)).epsilon(1e-9));
}
