// The shared flow machinery on problems with exact answers: a fixed bed (drag against the
// pressure gradient, tfm-numerics section 8) and a plane channel (Poiseuille).
#include <catch2/catch.hpp>

#include <cmath>

#include "quicksand/closures/registry.hpp"
#include "quicksand/fluid/field_view.hpp"
#include "quicksand/fluid/flow_solver.hpp"
#include "quicksand/scene/scene.hpp"

using namespace quicksand;

namespace {

// Iterate time steps of `dt` until the outer loop of a step converges in one iteration to `tol`:
// the steady state.
void run_to_steady_state(FlowSolver& solver, FlowState& state, FlowState& old, const FlowCoefficients& k, double dt,
                         double tol, int max_steps = 200) {
  for (int step = 0; step < max_steps; ++step) {
    old.copy_from(state);
    int outer = 0;
    for (; outer < 200; ++outer) {
      const OuterIterationReport r = solver.iterate(state, old, k, dt);
      if (r.momentum_residual < tol && r.continuity_residual < tol) break;
    }
    if (outer == 0) return;
  }
  FAIL("no steady state");
}

void fill(const StaggeredGrid& grid, Vec v, DM dm, const std::vector<double>& per_dof) {
  FieldView view(dm, v, false, true);
  for_each_owned(grid, [&](const GridIndex& g) {
    for (std::size_t m = 0; m < per_dof.size(); ++m) view(g, static_cast<PetscInt>(m)) = per_dof[m];
  });
}

}  // namespace

TEST_CASE("fixed bed: the pressure gradient carries the drag and the fluid's weight", "[solver][fixed-bed]") {
  // tfm-numerics section 8: solids held still at eps_s, superficial velocity U = eps_f u_f,
  // -dp/dy - rho_f g = beta U / eps_f^2, exactly, for whatever beta the closure gives.
  const scene::Scene s = scene::parse_scene(R"(
[domain]
dimension = 2
length = [0.02, 0.1]
[mesh]
cells = [2, 20]
[fluid]
density = 1000.0
viscosity = 1.0e-3
[[solids]]
diameter = 1.0e-3
density = 2650.0
restitution = 0.6
friction_angle = 30.0
[closures]
eps_star = 0.37
[walls]
fluid = "free-slip"
[[boundaries]]
name = "inlet"
type = "velocity-inflow"
side = "y-"
velocity = 1.0e-3
[[boundaries]]
name = "outlet"
type = "pressure-outflow"
side = "y+"
pressure = 0.0
pressure_reference = "gauge"
[time]
end = 1.0
dt = 1.0
)", "fixed_bed.toml");
  const double eps_s = 0.6, eps_f = 0.4, U = 1.0e-3, rho_f = 1000.0, mu_f = 1.0e-3, g = 9.81;
  for (const char* law : {"ergun", "syamlal-obrien"}) {
    CAPTURE(law);
    const double beta = closures::make_drag(law)->beta({eps_f, eps_s, U / eps_f, 1.0e-3, rho_f, mu_f});
    StaggeredGrid grid(PETSC_COMM_WORLD, s, 2);
    FlowSettings settings;
    settings.density = {rho_f, 2650.0};
    settings.gravity = {0.0, -g, 0.0};
    settings.patch_pressure = {0.0, 0.0};
    settings.solids_fixed = true;
    settings.momentum_relaxation = 0.9;
    FlowSolver solver(grid, settings);
    FlowState state(grid), old(grid);
    FlowCoefficients k(grid);
    fill(grid, state.fractions, grid.phase_dm(), {eps_f, eps_s});
    fill(grid, k.viscosity, grid.phase_dm(), {eps_f * mu_f, 0.0});
    fill(grid, k.drag, grid.phase_dm(), {0.0, beta});
    fill(grid, k.solids_pressure, grid.phase_dm(), {0.0, 0.0});
    solver.apply_boundary_values(state);
    run_to_steady_state(solver, state, old, k, 10.0, 1e-12);

    FieldView p(grid.cell_dm(), state.pressure, false);
    FieldView v(grid.phase_dm(), state.velocity[1], false);
    const double expected_gradient = beta * U / (eps_f * eps_f) + rho_f * g;
    int checked = 0;
    for_each_owned(grid, [&](const GridIndex& c) {
      // Above the first cell: the water entering at U speeds up to U/eps_f across the inlet face,
      // and that momentum flux costs a little pressure there (rho_f u^2 over a cell, 5e-5 of the drag).
      if (!grid.is_cell(c) || c.j() == grid.first_cell(1) || c.j() >= grid.last_cell(1) || !p.contains(shifted(c, 1, 1))) return;
      const double gradient = (p(c) - p(shifted(c, 1, 1))) / grid.centre_distance(1, c.j());
      CHECK(gradient == Approx(expected_gradient).epsilon(1e-8));
      CHECK(v(c, 0) == Approx(U / eps_f).epsilon(1e-8));  // interstitial velocity U/eps_f
      CHECK(v(c, 1) == 0.0);
      ++checked;
    });
    CHECK(checked > 0);
  }
}

namespace {

// Steady plane Poiseuille flow between no-slip walls at y = 0 and y = h, driven by the pressure
// difference between two pressure patches. Returns the flow rate error against the exact
// Q = -(dp/dx) h^3/(12 mu), with dp/dx measured between interior cell centres.
double poiseuille_flow_rate_error(int cells_across) {
  const std::string text = R"(
[domain]
dimension = 2
length = [0.05, 0.01]
gravity = [0.0, 0.0]
[mesh]
cells = [10, )" + std::to_string(cells_across) + R"(]
[fluid]
density = 1000.0
viscosity = 1.0
[time]
end = 1.0
dt = 1.0
[[boundaries]]
name = "inlet"
type = "pressure-inflow"
side = "x-"
pressure = 6.0
pressure_reference = "gauge"
[[boundaries]]
name = "outlet"
type = "pressure-outflow"
side = "x+"
pressure = 0.0
pressure_reference = "gauge"
)";
  const scene::Scene s = scene::parse_scene(text, "channel.toml");
  const double mu = 1.0, h = 0.01;
  StaggeredGrid grid(PETSC_COMM_WORLD, s, 1);
  FlowSettings settings;
  settings.density = {1000.0};
  settings.patch_pressure = {6.0, 0.0};
  settings.momentum_relaxation = 0.5;
  FlowSolver solver(grid, settings);
  FlowState state(grid), old(grid);
  FlowCoefficients k(grid);
  fill(grid, state.fractions, grid.phase_dm(), {1.0});
  fill(grid, k.viscosity, grid.phase_dm(), {mu});
  solver.apply_boundary_values(state);
  run_to_steady_state(solver, state, old, k, 100.0, 1e-9);
  // The flow rate through the faces of one column in the middle, and dp/dx beside it (serial).
  FieldView u(grid.phase_dm(), state.velocity[0], false);
  FieldView p(grid.cell_dm(), state.pressure, false);
  const PetscInt column = 5;
  double flow_rate = 0;
  for (PetscInt j = grid.first_cell(1); j <= grid.last_cell(1); ++j) flow_rate += u(column, j, 0) * grid.width(1, j);
  const GridIndex left{column, grid.first_cell(1), 0}, right{column + 1, grid.first_cell(1), 0};
  const double gradient = (p(right) - p(left)) / grid.centre_distance(0, column);
  const double exact = -gradient * h * h * h / (12.0 * mu);
  return std::abs(flow_rate - exact) / exact;
}

}  // namespace

TEST_CASE("plane Poiseuille flow: the viscous discretisation converges at second order", "[solver][verification]") {
  // Expected order 2: central differences inside, the wall half a cell from the first centre.
  const double coarse = poiseuille_flow_rate_error(8);
  const double medium = poiseuille_flow_rate_error(16);
  const double fine = poiseuille_flow_rate_error(32);
  const double order_coarse = std::log2(coarse / medium), order_fine = std::log2(medium / fine);
  CAPTURE(coarse, medium, fine, order_coarse, order_fine);
  // The discrete solution is known exactly: the parabola at the centres plus a uniform
  // G h^2/(8 mu) (the wall cell's half-cell flux takes it up), so that with the midpoint sum
  // the flow rate exceeds the exact one by G H h^2/(6 mu), i.e. by 2 (h/H)^2 = 2/N^2 relative.
  // What is left is the outer iteration's (stopped at residuals of 1e-9): below 1e-3 of it.
  CHECK(coarse == Approx(2.0 / (8.0 * 8.0)).epsilon(1e-3));
  CHECK(medium == Approx(2.0 / (16.0 * 16.0)).epsilon(1e-3));
  CHECK(fine == Approx(2.0 / (32.0 * 32.0)).epsilon(1e-3));
  CHECK(order_fine == Approx(2.0).margin(0.1));
  CHECK(order_coarse == Approx(2.0).margin(0.2));
}

namespace {

// Manufactured steady flow in a doubly periodic box of side 2 pi:
//   u = sin x cos y,  v = -cos x sin y  (divergence-free),  p = 0,
// held by the body force f = rho (u . grad) u - mu lap u, with (u . grad) u = (sin x cos x, sin y cos y)/... :
//   (u . grad) u = (sin x cos x, sin y cos y),  lap u = -2 u.
// Returns the largest error of the face velocities on an n x n grid. Its convective part is what
// the limited-convection order study below measures.
// With viscosity_variation = c the viscosity varies across the box, mu(x) = mu0 (1 + c sin x), and
// the full stress div(mu (grad u + grad u^T)) = mu lap u + (grad u + grad u^T) . grad mu adds
// 2 mu0 c cos^2 x cos y along x (along y its extra part, (du/dy + dv/dx) dmu/dx, is zero).
double manufactured_flow_error(int n, double rho, double mu, scene::Convection scheme, double viscosity_variation = 0.0) {
  const double pi = 3.14159265358979323846, side = 2.0 * pi;
  const std::string text = R"(
[domain]
dimension = 2
length = [)" + std::to_string(side) + ", " + std::to_string(side) + R"(]
gravity = [0.0, 0.0]
periodic = ["x", "y"]
[mesh]
cells = [)" + std::to_string(n) + ", " + std::to_string(n) + R"(]
[fluid]
density = 1.0
viscosity = 1.0
[time]
end = 1.0
dt = 1.0
)";
  const scene::Scene s = scene::parse_scene(text, "manufactured.toml");
  StaggeredGrid grid(PETSC_COMM_WORLD, s, 1);
  FlowSettings settings;
  settings.density = {rho};
  settings.momentum_relaxation = 0.7;
  settings.pressure_relaxation = 0.3;
  settings.convection = scheme;
  const double c = viscosity_variation;
  auto viscosity = [mu, c](double x) { return mu * (1.0 + c * std::sin(x)); };
  settings.fluid_body_force = [rho, mu, c, viscosity](const std::array<double, 3>& x) {
    const double u = std::sin(x[0]) * std::cos(x[1]), v = -std::cos(x[0]) * std::sin(x[1]);
    const double mu_x = viscosity(x[0]), cos_x = std::cos(x[0]);
    return std::array<double, 3>{rho * std::sin(x[0]) * cos_x + 2.0 * mu_x * u - 2.0 * mu * c * cos_x * cos_x * std::cos(x[1]),
                                 rho * std::sin(x[1]) * std::cos(x[1]) + 2.0 * mu_x * v, 0.0};
  };
  FlowSolver solver(grid, settings);
  FlowState state(grid), old(grid);
  FlowCoefficients k(grid);
  fill(grid, state.fractions, grid.phase_dm(), {1.0});
  {
    FieldView cell_viscosity(grid.phase_dm(), k.viscosity, false, true);
    for_each_owned(grid, [&](const GridIndex& g) { cell_viscosity(g) = viscosity(grid.centre(0, g[0])); });
  }
  run_to_steady_state(solver, state, old, k, 1e3, 1e-6, 400);
  double error = 0;
  for (int a = 0; a < 2; ++a) {
    FieldView u(grid.phase_dm(), state.velocity[a], false);
    for_each_owned(grid, [&](const GridIndex& g) {
      const double x = a == 0 ? grid.centre(0, g.i()) + 0.5 * grid.width(0, g.i()) : grid.centre(0, g.i());
      const double y = a == 1 ? grid.centre(1, g.j()) + 0.5 * grid.width(1, g.j()) : grid.centre(1, g.j());
      const double exact = a == 0 ? std::sin(x) * std::cos(y) : -std::cos(x) * std::sin(y);
      error = std::max(error, std::abs(u(g, 0) - exact));
    });
  }
  return error;
}

}  // namespace

TEST_CASE("manufactured flow: the viscous discretisation is second order on a periodic box", "[solver][verification]") {
  // Viscous-dominated (rho = 0.01, mu = 1): central diffusion, expected order 2.
  {
    const double e1 = manufactured_flow_error(8, 0.01, 1.0, scene::Convection::upwind);
    const double e2 = manufactured_flow_error(16, 0.01, 1.0, scene::Convection::upwind);
    const double e3 = manufactured_flow_error(32, 0.01, 1.0, scene::Convection::upwind);
    CAPTURE(e1, e2, e3);
    CHECK(std::log2(e2 / e3) == Approx(2.0).margin(0.15));
  }
}

TEST_CASE("manufactured flow with a varying viscosity: the full viscous stress is second order", "[solver][verification]") {
  // mu = 1 + 0.5 sin x: the transposed part of the stress is half the viscous force's size here;
  // without it the error stays at that size on every grid.
  const double e1 = manufactured_flow_error(8, 0.01, 1.0, scene::Convection::upwind, 0.5);
  const double e2 = manufactured_flow_error(16, 0.01, 1.0, scene::Convection::upwind, 0.5);
  const double e3 = manufactured_flow_error(32, 0.01, 1.0, scene::Convection::upwind, 0.5);
  CAPTURE(e1, e2, e3);
  CHECK(std::log2(e2 / e3) == Approx(2.0).margin(0.2));
  CHECK(e3 < 0.01);
}

TEST_CASE("manufactured flow: limited convection is second order, upwind first", "[solver][verification][convection]") {
  // The same field with inertia: rho = 2, mu = 1 on the 2 pi box (cell Peclet number
  // rho |u| h / mu from 0.8 at 16 cells to 0.2 at 64), so convection is a leading part of the
  // error. Superbee by deferred correction is second order on a smooth profile (psi(1) = 1: the
  // face value is the linear interpolation); at the extrema of u the ratio r <= 0 switches a few
  // faces to upwind, which the maximum norm sees as a small first-order part. First-order upwind
  // approaches order 1 from below on these grids (0.73 from 16 to 32 cells, 0.86 from 32 to 64).
  const double rho = 2.0, mu = 1.0;
  const double s16 = manufactured_flow_error(16, rho, mu, scene::Convection::superbee);
  const double s32 = manufactured_flow_error(32, rho, mu, scene::Convection::superbee);
  const double s64 = manufactured_flow_error(64, rho, mu, scene::Convection::superbee);
  const double u32 = manufactured_flow_error(32, rho, mu, scene::Convection::upwind);
  const double u64 = manufactured_flow_error(64, rho, mu, scene::Convection::upwind);
  CAPTURE(s16, s32, s64, u32, u64);
  CHECK(std::log2(s16 / s32) > 1.4);                          // pre-asymptotic: 1.56
  CHECK(std::log2(s32 / s64) == Approx(2.0).margin(0.2));    // 2.07
  CHECK(std::log2(u32 / u64) == Approx(1.0).margin(0.2));    // 0.86
  CHECK(s64 < u64 / 10.0);                                    // 0.0017 against 0.032
}

namespace {

// Steady flow at superficial velocity U up through solids held still at a fraction rising
// linearly with height, eps_s = s0 + k y, with no drag, a constant shear viscosity mu and second
// viscosity lambda. Continuity gives v = U / eps_f with eps_f = 1 - s0 - k y, and the 1D momentum
// balance rho U v' = -eps_f p' + (2 mu + lambda) v'' integrates in closed form between heights a
// and b (v' = U k / eps_f^2, v'' = 2 U k^2 / eps_f^3):
//   p(b) - p(a) = (2 mu + lambda) (2 U k / 3) (eps_f(b)^-3 - eps_f(a)^-3) - (rho U^2 / 2) (eps_f(b)^-2 - eps_f(a)^-2).
// Returns the relative error of the solver's p(b) - p(a) between the centres of the 4th cell and
// the 4th from the top; `expected` receives the closed form's value.
double expanding_flow_pressure_error(int cells, double lambda, double* expected) {
  const std::string text = R"(
[domain]
dimension = 2
length = [0.02, 0.1]
gravity = [0.0, 0.0]
[mesh]
cells = [2, )" + std::to_string(cells) + R"(]
[fluid]
density = 1.0
viscosity = 1.0
[[solids]]
diameter = 1.0e-3
density = 2650.0
restitution = 0.6
friction_angle = 30.0
[closures]
eps_star = 0.37
[walls]
fluid = "free-slip"
[[boundaries]]
name = "inlet"
type = "velocity-inflow"
side = "y-"
velocity = 1.0e-2
[[boundaries]]
name = "outlet"
type = "pressure-outflow"
side = "y+"
pressure = 0.0
pressure_reference = "gauge"
[time]
end = 1.0
dt = 1.0
)";
  const scene::Scene s = scene::parse_scene(text, "expanding_flow.toml");
  const double U = 1.0e-2, rho = 1.0, mu = 1.0, s0 = 0.2, k = 3.0;
  StaggeredGrid grid(PETSC_COMM_WORLD, s, 2);
  FlowSettings settings;
  settings.density = {rho, 2650.0};
  settings.patch_pressure = {0.0, 0.0};
  settings.solids_fixed = true;
  settings.momentum_relaxation = 0.5;
  // The fluid fraction at the faces by a limiter: on a linear profile it is the exact face value,
  // where upwind would take the cell's below and shift v = U/eps_f by half a cell (first order).
  settings.fraction_convection = scene::Convection::superbee;
  FlowSolver solver(grid, settings);
  FlowState state(grid), old(grid);
  FlowCoefficients coefficients(grid);
  {
    FieldView eps(grid.phase_dm(), state.fractions, false, true);
    for_each_owned(grid, [&](const GridIndex& g) {
      const double solids = s0 + k * grid.centre(1, g[1]);
      eps(g, 0) = 1.0 - solids;
      eps(g, 1) = solids;
    });
  }
  fill(grid, coefficients.viscosity, grid.phase_dm(), {mu, 0.0});
  fill(grid, coefficients.second_viscosity, grid.phase_dm(), {lambda, 0.0});
  solver.apply_boundary_values(state);
  run_to_steady_state(solver, state, old, coefficients, 100.0, 1e-12);

  FieldView p(grid.cell_dm(), state.pressure, false);
  const PetscInt low = grid.first_cell(1) + 3, high = grid.last_cell(1) - 3;
  const GridIndex a{grid.first_cell(0), low, 0}, b{grid.first_cell(0), high, 0};
  auto eps_f = [&](PetscInt j) { return 1.0 - s0 - k * grid.centre(1, j); };
  *expected = (2.0 * mu + lambda) * (2.0 * U * k / 3.0) * (std::pow(eps_f(high), -3) - std::pow(eps_f(low), -3)) -
              0.5 * rho * U * U * (std::pow(eps_f(high), -2) - std::pow(eps_f(low), -2));
  return (p(b) - p(a)) / *expected - 1.0;
}

}  // namespace

TEST_CASE("an expanding flow's pressure carries the bulk part of its viscous stress", "[solver][verification]") {
  // Through a bed whose fluid fraction falls with height the water speeds up, so tr(D) = v' is
  // not zero and lambda tr(D) adds to the normal stress 2 mu v'. With lambda = 2 mu it doubles
  // the viscous pressure change; leaving the term out would miss half of it.
  double expected_coarse = 0, expected_fine = 0;
  const double coarse = expanding_flow_pressure_error(20, 2.0, &expected_coarse);
  const double fine = expanding_flow_pressure_error(40, 2.0, &expected_fine);
  CAPTURE(coarse, fine, expected_coarse, expected_fine);
  // Second order: halving the cells quarters the error (1.0e-4 on 20 cells, 2.8e-5 on 40; the
  // upwind convection of the momentum adds a first-order error of order rho U h / mu, 1e-6 of it).
  CHECK(std::abs(fine) < 1e-4);
  CHECK(std::abs(coarse / fine) == Approx(4.0).margin(0.5));
}
