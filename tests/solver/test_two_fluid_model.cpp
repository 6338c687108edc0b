// Verification of the two-fluid model on problems whose answer is known independently.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "quicksand/closures/registry.hpp"
#include "quicksand/fluid/field_view.hpp"
#include "quicksand/scene/scene.hpp"
#include "quicksand/tfm/two_fluid_model.hpp"
#include "../support/coupling_option.hpp"

using namespace quicksand;

namespace {

const char* const packed_bed_scene = R"(
[domain]
dimension = 2
length = [0.05, 0.2]
[mesh]
cells = [5, 40]
[fluid]
density = 1000.0
viscosity = 1.0e-3
[[solids]]
diameter = 0.9e-3
density = 2680.0
restitution = 0.6
friction_angle = 30.0
[closures]
drag = "syamlal-obrien"
eps_star = 0.36
[initial]
bed_state = "equilibrium"
[[initial.regions]]
min = [0.0, 0.0]
max = [0.05, 0.1]
eps_s = [0.64]
[[boundaries]]
name = "top"
type = "pressure-outflow"
side = "y+"
pressure = 0.0
pressure_reference = "gauge"
[time]
end = 0.1
dt = 1.0e-3
[numerics]
tolerance = 1.0e-6
)";

double max_abs(Vec v) {
  PetscReal norm = 0;
  VecNorm(v, NORM_INFINITY, &norm);
  return norm;
}

}  // namespace

TEST_CASE("a packed bed at rest stays at rest, its solids pressure carrying its buoyant weight", "[tfm][verification]") {
  const scene::Scene s = testing::parse_test_scene(packed_bed_scene, "packed_bed.toml");
  tfm::TwoFluidModel model(PETSC_COMM_WORLD, s);
  for (int step = 0; step < 100; ++step) {
    const tfm::StepReport r = model.advance(1e-3);
    INFO("step " << step << ": " << r.failure);
    REQUIRE(r.converged);
  }
  const auto& grid = model.grid();
  for (int a = 0; a < 2; ++a) CHECK(max_abs(model.state().velocity[a]) < 1e-9);
  model.update_coefficients();
  FieldView p(grid.cell_dm(), model.state().pressure, false);
  FieldView hydrostatic(grid.cell_dm(), model.hydrostatic_pressure(), false);
  FieldView p_s(grid.phase_dm(), model.coefficients().solids_pressure, false);
  FieldView eps(grid.phase_dm(), model.state().fractions, false);
  const double buoyant = (2680.0 - 1000.0) * 9.81;
  int bed_pairs = 0;
  for_each_owned(grid, [&](const GridIndex& c) {
    if (!grid.is_cell(c)) return;
    // Hydrostatic fluid pressure, to 1e-6 of its scale rho_f g H.
    CHECK(std::abs(p(c) - hydrostatic(c)) < 1e-6 * 1000.0 * 9.81 * 0.2);
    const GridIndex above = shifted(c, 1, 1);
    if (!grid.is_cell(above) || !p.contains(above) || eps(above, 1) < 0.1) return;
    // d p_s/dy = -eps_s (rho_s - rho_f) g between neighbouring centres, within 1%.
    const double gradient = (p_s(above, 1) - p_s(c, 1)) / grid.centre_distance(1, c.j());
    const double weight = 0.5 * (eps(c, 1) + eps(above, 1)) * buoyant;
    CHECK(-gradient == Approx(weight).epsilon(0.01));
    ++bed_pairs;
  });
  CHECK(bed_pairs > 0);
}

TEST_CASE("a layered bed of two mixtures rests on the packing limit of each cell's own mixture", "[tfm][verification][polydisperse]") {
  // Below, fine and coarse sand mixed (Yu-Standish: eps_s,max = 0.710 for 0.26 : 0.46 of 0.3 and
  // 0.9 mm, each 0.63 alone, from `quicksand closure packing yu-standish d=3e-4,9e-4
  // eps_s=0.26,0.46 eps_s_max=0.63,0.63`); above, the coarse sand alone (0.63). The start-up
  // state packs each layer against its own limit. With one eps_star for the whole bed (the lower
  // mixture's 0.290) the coarse layer at 0.64 would lie below its plastic limit and carry no
  // solids pressure: it would fall into the mixture.
  const scene::Scene s = testing::parse_test_scene(R"(
[domain]
dimension = 2
length = [0.03, 0.15]
[mesh]
cells = [3, 30]
[fluid]
density = 1000.0
viscosity = 1.0e-3
[[solids]]
name = "fine"
diameter = 0.3e-3
density = 2680.0
restitution = 0.6
friction_angle = 30.0
[[solids]]
name = "coarse"
diameter = 0.9e-3
density = 2680.0
restitution = 0.6
friction_angle = 30.0
[closures]
drag = "syamlal-obrien"
packing = "yu-standish"
[initial]
bed_state = "equilibrium"
[[initial.regions]]
name = "mixture"
min = [0.0, 0.0]
max = [0.03, 0.05]
eps_s = [0.26, 0.46]
[[initial.regions]]
name = "coarse"
min = [0.0, 0.05]
max = [0.03, 0.1]
eps_s = [0.0, 0.64]
[[boundaries]]
name = "top"
type = "pressure-outflow"
side = "y+"
pressure = 0.0
pressure_reference = "gauge"
[time]
end = 0.05
dt = 1.0e-3
[numerics]
tolerance = 1.0e-6
linear_tolerance = 1.0e-8
)", "layered.toml");
  tfm::TwoFluidModel model(PETSC_COMM_WORLD, s);
  for (int step = 0; step < 50; ++step) {
    const tfm::StepReport r = model.advance(1e-3);
    INFO("step " << step << ": " << r.failure);
    REQUIRE(r.converged);
  }
  for (int a = 0; a < 2; ++a) CHECK(max_abs(model.state().velocity[a]) < 1e-9);
}

TEST_CASE("a closed box conserves the mass of every phase while a loose bed settles", "[tfm][verification]") {
  // A bed filled loose (eps_s = 0.5, below the packing 0.64) settles: sand falls, water rises,
  // nothing crosses the walls, and the discrete continuity equations are conservative.
  const scene::Scene s = testing::parse_test_scene(R"(
[domain]
dimension = 2
length = [0.04, 0.08]
[mesh]
cells = [4, 16]
[fluid]
density = 1000.0
viscosity = 1.0e-3
[[solids]]
diameter = 0.9e-3
density = 2680.0
restitution = 0.6
friction_angle = 30.0
[closures]
drag = "syamlal-obrien"
eps_star = 0.36
[initial]
bed_state = "as-filled"
[[initial.regions]]
min = [0.0, 0.0]
max = [0.04, 0.04]
eps_s = [0.5]
[time]
end = 0.1
dt = 1.0e-3
[numerics]
tolerance = 1.0e-11
max_outer_iterations = 200
)", "closed_box.toml");
  tfm::TwoFluidModel model(PETSC_COMM_WORLD, s);
  const double fluid0 = model.mass(0), solids0 = model.mass(1);
  for (int step = 0; step < 20; ++step) {
    const tfm::StepReport r = model.advance(1e-3);
    INFO("step " << step << ": " << r.failure);
    REQUIRE(r.converged);
  }
  // Something moved: the sand is settling.
  PetscReal speed = 0;
  VecNorm(model.state().velocity[1], NORM_INFINITY, &speed);
  CHECK(speed > 1e-4);
  CHECK(model.mass(1) == Approx(solids0).epsilon(1e-10));
  CHECK(model.mass(0) == Approx(fluid0).epsilon(1e-10));
}

TEST_CASE("homogeneous fluidization: the bed expands to the porosity its drag law implies", "[tfm][verification]") {
  // Water at U = 0.04 m/s, twice the Syamlal-O'Brien minimum fluidization of 0.9 mm sand.
  // At steady state the solids rest and the drag carries their buoyant weight; with the
  // buoyancy shared through the pressure gradient (MFiX's form) the two momentum balances give
  //   beta(eps_f, U/eps_f) U/eps_f^2 = (1 - eps_f)(rho_s - rho_f) g,
  // solved here by bisection on the closure alone, independently of the solver.
  const double U = 0.04, g = 9.81, rho_f = 1000.0, rho_s = 2680.0, d = 0.9e-3, mu_f = 1e-3;
  const auto drag = closures::make_drag("syamlal-obrien");
  double low = 0.37, high = 0.99;
  for (int i = 0; i < 100; ++i) {
    const double eps_f = 0.5 * (low + high);
    const double excess =
        drag->beta({eps_f, 1.0 - eps_f, U / eps_f, d, rho_f, mu_f}) * U / (eps_f * eps_f) - (1.0 - eps_f) * (rho_s - rho_f) * g;
    (excess > 0 ? low : high) = eps_f;
  }
  const double expected = 0.5 * (low + high);
  const scene::Scene s = testing::parse_test_scene(R"(
[domain]
dimension = 2
length = [0.01, 0.2]
[mesh]
cells = [1, 20]
[fluid]
density = 1000.0
viscosity = 1.0e-3
[[solids]]
diameter = 0.9e-3
density = 2680.0
restitution = 0.6
friction_angle = 30.0
[closures]
drag = "syamlal-obrien"
eps_star = 0.36
granular_temperature = "none"
[initial]
bed_state = "as-filled"
[[initial.regions]]
min = [0.0, 0.0]
max = [0.01, 0.05]
eps_s = [0.6]
[walls]
fluid = "free-slip"
solids = "free-slip"
[[boundaries]]
name = "inlet"
type = "velocity-inflow"
side = "y-"
velocity = 0.04
[[boundaries]]
name = "top"
type = "pressure-outflow"
side = "y+"
pressure = 0.0
pressure_reference = "gauge"
[time]
end = 3.0
dt = 2.0e-3
[numerics]
tolerance = 1.0e-7
max_outer_iterations = 100
)", "fluidization.toml");
  tfm::TwoFluidModel model(PETSC_COMM_WORLD, s);
  // The bed first rises as a plug and rains back: steps that do not converge are cut and
  // retried, as the time loop does.
  double t = 0, dt = 5e-3;
  while (t < 2.0) {
    const tfm::StepReport r = model.advance(dt);
    if (r.converged) {
      t += dt;
      dt = std::min(dt / 0.9, 5e-3);
    } else {
      dt *= 0.5;
      INFO("t = " << t << ": " << r.failure);
      REQUIRE(dt > 1e-6);
    }
  }
  const auto& grid = model.grid();
  FieldView eps(grid.phase_dm(), model.state().fractions, false);
  // The bed's cells away from its bottom (the inlet) and from the three cells of its top, where
  // the interface is smeared over the upwind scheme's few cells.
  std::vector<double> porosity;
  for_each_owned(grid, [&](const GridIndex& c) {
    if (grid.is_cell(c)) porosity.push_back(eps(c, 0));
  });
  CAPTURE(expected);
  int in_bed = 0;
  for (std::size_t j = 2; j + 3 < porosity.size() && porosity[j + 3] < 0.9; ++j) {
    CAPTURE(j);
    CHECK(porosity[j] == Approx(expected).epsilon(0.02));
    ++in_bed;
  }
  CHECK(in_bed >= 3);
  // Solids mass stayed in the column: the bed holds 0.6 * 0.05 m of sand per unit width.
  CHECK(model.mass(1) == Approx(rho_s * 0.6 * 0.05 * 0.01).epsilon(1e-8));
}

namespace {

// Height of the solids' centre of mass [m].
double solids_centroid(const tfm::TwoFluidModel& model) {
  const auto& grid = model.grid();
  FieldView eps(grid.phase_dm(), model.state().fractions, false);
  double moment = 0, mass = 0;
  for_each_owned(grid, [&](const GridIndex& c) {
    if (!grid.is_cell(c)) return;
    moment += eps(c, 1) * grid.volume(c) * grid.centre(1, c.j());
    mass += eps(c, 1) * grid.volume(c);
  });
  return moment / mass;
}

// A packed bed 0.1 m deep under 0.05 m of water, seeping upwards under the excess inlet pressure
// of a hydraulic gradient i across the bed. Returns the rate at which the solids' centre of mass
// rises over the last third of `duration` seconds, and the bed's mean porosity at the start.
// The bed is `depth` deep in a column `height` tall on `cells` rows (by default 0.1 m of bed under
// 0.05 m of water on 5 mm rows).
std::pair<double, double> seepage_column(double gradient, double duration, double depth = 0.1, double height = 0.15, int cells = 30) {
  const double rho_f = 1000.0, g = 9.81;
  const double excess = gradient * rho_f * g * depth;
  const std::string text = R"(
[domain]
dimension = 2
length = [0.01, )" + std::to_string(height) + R"(]
[mesh]
cells = [1, )" + std::to_string(cells) + R"(]
[fluid]
density = 1000.0
viscosity = 1.0e-3
[[solids]]
diameter = 0.9e-3
density = 2650.0
restitution = 0.6
friction_angle = 30.0
[closures]
drag = "ergun"
eps_star = 0.4
[initial]
bed_state = "equilibrium"
[[initial.regions]]
min = [0.0, 0.0]
max = [0.01, )" + std::to_string(depth) + R"(]
eps_s = [0.6]
[walls]
fluid = "free-slip"
solids = "free-slip"
[[boundaries]]
name = "inlet"
type = "pressure-inflow"
side = "y-"
pressure = )" + std::to_string(excess) + R"(
pressure_reference = "excess"
[[boundaries]]
name = "top"
type = "pressure-outflow"
side = "y+"
pressure = 0.0
pressure_reference = "gauge"
[time]
end = 1.0
dt = 2.0e-3
[numerics]
tolerance = 1.0e-6
max_outer_iterations = 100
)";
  const scene::Scene s = testing::parse_test_scene(text, "seepage.toml");
  tfm::TwoFluidModel model(PETSC_COMM_WORLD, s);
  double porosity = 0;
  int bed_cells = 0;
  {
    FieldView eps(model.grid().phase_dm(), model.state().fractions, false);
    for_each_owned(model.grid(), [&](const GridIndex& c) {
      if (model.grid().is_cell(c) && eps(c, 1) > 0.1) {
        porosity += eps(c, 0);
        ++bed_cells;
      }
    });
  }
  double t = 0, dt = 2e-3, start = solids_centroid(model);
  bool measuring = false;
  while (t < duration) {
    if (!measuring && t >= 2.0 * duration / 3.0) {
      start = solids_centroid(model);
      measuring = true;
    }
    const tfm::StepReport r = model.advance(dt);
    if (r.converged) {
      t += dt;
      dt = std::min(dt / 0.9, 2e-3);
    } else {
      dt *= 0.5;
      if (dt < 1e-7) throw std::runtime_error("seepage column: " + r.failure);
    }
  }
  return {(solids_centroid(model) - start) / (duration / 3.0), porosity / bed_cells};
}

}  // namespace

TEST_CASE("upward seepage: a free bed starts to move at Terzaghi's critical gradient", "[tfm][verification]") {
  // Terzaghi: the seepage force carries the buoyant weight at i_c = (G_s - 1)(1 - n) (seed 002
  // eq. 15), with G_s = 2.65 and n the bed's porosity. Below it the bed stays put; above it the
  // effective stress is gone and the bed heaves. Below it the bed only unloads: the Schaeffer
  // bed is slightly compressible and expands by a fraction of a millimetre as the seepage takes
  // its effective stress, then stops; above it the heave goes on.
  const double n = seepage_column(0.0, 0.0).second;
  const double critical = (2.65 - 1.0) * (1.0 - n);
  CAPTURE(n, critical);
  const double below = seepage_column(0.95 * critical, 0.3).first;
  const double above = seepage_column(1.05 * critical, 0.3).first;
  CAPTURE(below, above);
  CHECK(std::abs(below) < 2e-4);  // m/s: a bed at rest after its unloading
  CHECK(above > 2e-3);            // m/s: a heaving bed
}

TEST_CASE("upward seepage on coarse cells: the inlet's pressure acts at the screen, and the onset is Terzaghi's", "[tfm][verification][boundaries]") {
  // A 30 mm bed on 5 mm rows: had the inlet's pressure acted half a row below the screen, the
  // bed would also carry that half row's drag and fail at i_c (1 + dy / (2 h)) = 1.083 i_c.
  const double depth = 0.03, height = 0.045;
  const int cells = 9;
  const double n = seepage_column(0.0, 0.0, depth, height, cells).second;
  const double critical = (2.65 - 1.0) * (1.0 - n);
  CAPTURE(n, critical);
  const double below = seepage_column(0.995 * critical, 0.3, depth, height, cells).first;
  const double above = seepage_column(1.005 * critical, 0.3, depth, height, cells).first;
  CAPTURE(below, above);
  // At rest once it has unloaded (found: 1.5e-6 m/s), and heaving at 0.5% above (found: 7.9e-4
  // m/s; with the pressure half a row below the screen the bed rests there too, at 5e-10 m/s).
  CHECK(std::abs(below) < 2e-5);
  CHECK(above > 2e-4);
}

TEST_CASE("a run on several MPI ranks matches the serial run to the solver tolerance", "[tfm][mpi]") {
  // The same settling box on all ranks (PETSC_COMM_WORLD) and on each rank alone
  // (PETSC_COMM_SELF); ctest runs this case on two ranks. Norms do not depend on the layout.
  const scene::Scene s = testing::parse_test_scene(R"(
[domain]
dimension = 2
length = [0.04, 0.08]
[mesh]
cells = [8, 16]
[fluid]
density = 1000.0
viscosity = 1.0e-3
[[solids]]
diameter = 0.9e-3
density = 2680.0
restitution = 0.6
friction_angle = 30.0
[closures]
drag = "syamlal-obrien"
eps_star = 0.36
[initial]
bed_state = "as-filled"
[[initial.regions]]
min = [0.0, 0.0]
max = [0.02, 0.05]
eps_s = [0.5]
[[boundaries]]
name = "top"
type = "pressure-outflow"
side = "y+"
pressure = 0.0
pressure_reference = "gauge"
[time]
end = 0.1
dt = 1.0e-3
[numerics]
tolerance = 1.0e-8
linear_tolerance = 1.0e-10
max_outer_iterations = 200
)", "ranks.toml");
  tfm::TwoFluidModel parallel(PETSC_COMM_WORLD, s), serial(PETSC_COMM_SELF, s);
  for (int step = 0; step < 10; ++step) {
    const tfm::StepReport on_all = parallel.advance(1e-3), alone = serial.advance(1e-3);
    REQUIRE(on_all.converged);
    REQUIRE(alone.converged);
    // The residuals are global sums: the same on any number of ranks (a rank's share counted
    // once per rank would double them on two), so both runs stop at the same iteration.
    CHECK(on_all.outer_iterations == alone.outer_iterations);
    // (The coupled iteration takes the continuity residuals to round-off, where only a margin
    // far below the tolerance compares them.)
    CHECK(on_all.solids_residual == Approx(alone.solids_residual).epsilon(0.01).margin(1e-12));
    CHECK(on_all.continuity_residual == Approx(alone.continuity_residual).epsilon(0.01).margin(1e-12));
    CHECK(on_all.momentum_residual == Approx(alone.momentum_residual).epsilon(0.01).margin(1e-12));
  }
  auto norm = [](Vec v) {
    PetscReal value = 0;
    VecNorm(v, NORM_2, &value);
    return value;
  };
  // The outer iterations stop at residuals of 1e-8, the inner solves two orders below; the
  // fields agree to that.
  CHECK(norm(parallel.state().pressure) == Approx(norm(serial.state().pressure)).epsilon(1e-8));
  CHECK(norm(parallel.state().fractions) == Approx(norm(serial.state().fractions)).epsilon(1e-8));
  for (int a = 0; a < 2; ++a) CHECK(norm(parallel.state().velocity[a]) == Approx(norm(serial.state().velocity[a])).epsilon(1e-6));
  CHECK(parallel.mass(1) == Approx(serial.mass(1)).epsilon(1e-12));
}

TEST_CASE("two identical solid phases move as one", "[tfm][verification][polydisperse]") {
  // The same sand given as one phase, and as two phases of half the fraction each: every
  // closure is shared between the phases in proportion (drag linear in eps_s, friction by volume
  // fraction), and the two never slip against each other, so the solids-solids drag does nothing.
  // The two runs must agree while the bed is lifted and rains back.
  auto column = [](const std::string& solids, const std::string& fractions) {
    return R"(
[domain]
dimension = 2
length = [0.01, 0.2]
[mesh]
cells = [1, 20]
[fluid]
density = 1000.0
viscosity = 1.0e-3
)" + solids + R"(
[closures]
drag = "syamlal-obrien"
eps_star = 0.36
granular_temperature = "none"
[initial]
bed_state = "as-filled"
[[initial.regions]]
min = [0.0, 0.0]
max = [0.01, 0.05]
eps_s = )" + fractions + R"(
[walls]
fluid = "free-slip"
solids = "free-slip"
[[boundaries]]
name = "inlet"
type = "velocity-inflow"
side = "y-"
velocity = 0.04
[[boundaries]]
name = "top"
type = "pressure-outflow"
side = "y+"
pressure = 0.0
pressure_reference = "gauge"
[time]
end = 1.0
dt = 2.0e-3
[numerics]
tolerance = 1.0e-9
max_outer_iterations = 200
)";
  };
  const std::string sand = "[[solids]]\nname = \"sand\"\ndiameter = 0.9e-3\ndensity = 2680.0\nrestitution = 0.6\nfriction_angle = 30.0\n";
  const std::string other = "[[solids]]\nname = \"same sand\"\ndiameter = 0.9e-3\ndensity = 2680.0\nrestitution = 0.6\nfriction_angle = 30.0\n";
  const scene::Scene one = testing::parse_test_scene(column(sand, "[0.6]"), "one.toml");
  const scene::Scene two = testing::parse_test_scene(column(sand + other, "[0.3, 0.3]"), "two.toml");
  tfm::TwoFluidModel single(PETSC_COMM_WORLD, one), split(PETSC_COMM_WORLD, two);
  CHECK(split.physics().solids_drag);
  double t = 0, dt = 2e-3;
  while (t < 0.3) {
    const tfm::StepReport a = single.advance(dt);
    const tfm::StepReport b = split.advance(dt);
    REQUIRE(a.converged == b.converged);
    if (a.converged) {
      t += dt;
    } else {
      dt *= 0.5;
      REQUIRE(dt > 1e-6);
    }
  }
  FieldView eps1(single.grid().phase_dm(), single.state().fractions, false);
  FieldView eps2(split.grid().phase_dm(), split.state().fractions, false);
  FieldView v1(single.grid().phase_dm(), single.state().velocity[1], false);
  FieldView v2(split.grid().phase_dm(), split.state().velocity[1], false);
  double moving = 0;
  for_each_owned(single.grid(), [&](const GridIndex& c) {
    // Cells the sand fills: in the few grains raining above the bed the two runs part, as the
    // regularisation of a nearly empty phase acts on half the fraction in the split run.
    if (!single.grid().is_cell(c) || eps1(c, 1) < 0.05) return;
    CHECK(eps2(c, 1) + eps2(c, 2) == Approx(eps1(c, 1)).margin(1e-7));
    CHECK(eps2(c, 1) == Approx(eps2(c, 2)).margin(1e-9));
    CHECK(v2(c, 1) == Approx(v1(c, 1)).margin(1e-6));
    CHECK(v2(c, 2) == Approx(v1(c, 1)).margin(1e-6));
    moving = std::max(moving, std::abs(v1(c, 1)));
  });
  CHECK(moving > 1e-3);  // the comparison is made while the sand moves
  CHECK(split.mass(1) + split.mass(2) == Approx(single.mass(1)).epsilon(1e-9));
}

TEST_CASE("a closed box conserves the mass of each of two solid phases while they segregate", "[tfm][verification][polydisperse]") {
  // Fine (0.5 mm) and coarse (1.2 mm) sand, mixed loose: they settle at different speeds and the
  // solids-solids drag couples them. Each phase's mass stays what it was.
  const scene::Scene s = testing::parse_test_scene(R"(
[domain]
dimension = 2
length = [0.04, 0.08]
[mesh]
cells = [4, 16]
[fluid]
density = 1000.0
viscosity = 1.0e-3
[[solids]]
name = "fine"
diameter = 0.5e-3
density = 2650.0
restitution = 0.6
friction_angle = 30.0
[[solids]]
name = "coarse"
diameter = 1.2e-3
density = 2650.0
restitution = 0.6
friction_angle = 30.0
[closures]
drag = "syamlal-obrien"
eps_star = 0.36
[initial]
bed_state = "as-filled"
[[initial.regions]]
min = [0.0, 0.02]
max = [0.04, 0.06]
eps_s = [0.2, 0.2]
[time]
end = 0.1
dt = 1.0e-3
[numerics]
tolerance = 1.0e-9
max_outer_iterations = 200
)", "segregation.toml");
  tfm::TwoFluidModel model(PETSC_COMM_WORLD, s);
  const double fine0 = model.mass(1), coarse0 = model.mass(2), water0 = model.mass(0);
  for (int step = 0; step < 20; ++step) {
    const tfm::StepReport r = model.advance(1e-3);
    INFO("step " << step << ": " << r.failure);
    REQUIRE(r.converged);
  }
  // The coarse grains fall faster than the fine ones.
  PetscReal fine_speed = 0, coarse_speed = 0;
  PetscInt where = 0;
  QS_CHECK(VecStrideMin(model.state().velocity[1], 1, &where, &fine_speed));
  QS_CHECK(VecStrideMin(model.state().velocity[1], 2, &where, &coarse_speed));
  CHECK(coarse_speed < fine_speed);
  CHECK(fine_speed < 0.0);
  CHECK(model.mass(1) == Approx(fine0).epsilon(1e-10));
  CHECK(model.mass(2) == Approx(coarse0).epsilon(1e-10));
  CHECK(model.mass(0) == Approx(water0).epsilon(1e-10));
}

TEST_CASE("a closed box conserves the mass of each of four solid phases while they segregate", "[tfm][verification][polydisperse]") {
  // PSD1's four size classes (seed 001 Table 3: 0.5, 0.9, 1.2 and 3 mm), mixed loose and
  // settling in a closed box: four speeds, six solids-solids drag pairs, the mixture's friction
  // once they pack on the floor. Each phase's mass stays what it was, to round-off over the
  // tolerance (the continuity rows are conservative face by face; 1e-9 of the flow through the
  // cells is what each step may leave).
  std::string solids;
  for (const char* diameter : {"0.5e-3", "0.9e-3", "1.2e-3", "3.0e-3"})
    solids += std::string("[[solids]]\nname = \"d") + diameter + "\"\ndiameter = " + diameter +
              "\ndensity = 2680.0\nrestitution = 0.6\nfriction_angle = 30.0\n";
  const scene::Scene s = testing::parse_test_scene(R"(
[domain]
dimension = 2
length = [0.04, 0.08]
[mesh]
cells = [4, 16]
[fluid]
density = 1000.0
viscosity = 1.0e-3
)" + solids + R"(
[closures]
drag = "syamlal-obrien"
solids_drag = "syamlal-1987"
radial_distribution = "lebowitz"
eps_star = 0.41
[initial]
bed_state = "as-filled"
[[initial.regions]]
min = [0.0, 0.02]
max = [0.04, 0.06]
eps_s = [0.08, 0.07, 0.08, 0.07]
[time]
end = 0.1
dt = 1.0e-3
[numerics]
tolerance = 1.0e-9
max_outer_iterations = 200
)", "four_phases.toml");
  tfm::TwoFluidModel model(PETSC_COMM_WORLD, s);
  std::array<double, 5> before{};
  for (int m = 0; m < 5; ++m) before[static_cast<std::size_t>(m)] = model.mass(m);
  double t = 0, dt = 1e-3;
  while (t < 0.02 - 1e-12) {
    const tfm::StepReport r = model.advance(dt);
    INFO("t = " << t << ": " << r.failure);
    if (r.converged) {
      t += dt;
    } else {
      dt *= 0.5;
      REQUIRE(dt > 1e-6);
    }
  }
  // The coarsest grains fall fastest, the finest slowest.
  std::array<PetscReal, 5> fastest{};
  PetscInt where = 0;
  for (int m = 1; m < 5; ++m) QS_CHECK(VecStrideMin(model.state().velocity[1], m, &where, &fastest[static_cast<std::size_t>(m)]));
  CHECK(fastest[4] < fastest[1]);
  CHECK(fastest[1] < 0.0);
  for (int m = 0; m < 5; ++m) CHECK(model.mass(m) == Approx(before[static_cast<std::size_t>(m)]).epsilon(1e-10));
}

namespace {

// A sine wave of solids, eps_s = 0.2 + 0.1 sin(k x), carried by water and sand moving together
// at U through a periodic channel (no gravity, free-slip walls, no slip between the phases, no
// solids stress: the uniform flow is an exact solution and the fractions are simply advected).
// Returns the Fourier amplitude of the wave after `steps` steps of dt over its initial one, and
// the extremes of eps_s over the run. `profile` replaces the sine wave when given: eps_s at x / L.
struct AdvectedWave {
  double amplitude_ratio, lowest, highest, solids_mass_change;
  long clipped_fractions;  // over all steps
};

AdvectedWave advect_wave(const std::string& fraction_convection, int cells, double courant, int steps,
                         const std::function<double(double)>& profile = {}) {
  const double length = 0.1, U = 0.01, dx = length / cells, dt = courant * dx / U;
  const double k = 2.0 * M_PI / length;
  const std::string text = R"(
[domain]
dimension = 2
length = [0.1, 0.005]
periodic = ["x"]
gravity = [0.0, 0.0]
[mesh]
cells = [)" + std::to_string(cells) + R"(, 2]
[fluid]
density = 1000.0
viscosity = 1.0e-3
[[solids]]
diameter = 1.0e-3
density = 2650.0
restitution = 0.9
friction_angle = 30.0
[closures]
drag = "syamlal-obrien"
granular_temperature = "none"
friction = "none"
eps_star = 0.36
[walls]
fluid = "free-slip"
solids = "free-slip"
[initial]
bed_state = "as-filled"
[[initial.regions]]
min = [0.0, 0.0]
max = [0.1, 0.005]
eps_s = [0.2]
[time]
end = 100.0
dt = 1.0e-3
[numerics]
convection = "upwind"
fraction_convection = ")" + fraction_convection + R"("
tolerance = 1.0e-10
max_outer_iterations = 200
)";
  const scene::Scene s = testing::parse_test_scene(text, "advected_wave.toml");
  tfm::TwoFluidModel model(PETSC_COMM_WORLD, s);
  const StaggeredGrid& grid = model.grid();
  {
    FieldView eps(grid.phase_dm(), model.state().fractions, false, true);
    for_each_owned(grid, [&](const GridIndex& c) {
      const double x = grid.centre(0, c[0]);
      const double solids = profile ? profile(x / length) : 0.2 + 0.1 * std::sin(k * x);
      eps(c, 1) = solids;
      eps(c, 0) = 1.0 - solids;
    });
  }
  for (int a = 0; a < 2; ++a) VecSet(model.state().velocity[a], a == 0 ? U : 0.0);
  // The wave's Fourier amplitude on the interior cells (sin and cos parts, so a shift is no loss).
  auto amplitude = [&]() {
    double sums[2] = {0, 0}, global[2];
    FieldView eps(grid.phase_dm(), model.state().fractions, false);
    for_each_owned(grid, [&](const GridIndex& c) {
      if (!grid.is_cell(c)) return;
      const double x = grid.centre(0, c[0]);
      sums[0] += (eps(c, 1) - 0.2) * std::sin(k * x);
      sums[1] += (eps(c, 1) - 0.2) * std::cos(k * x);
    });
    MPI_Allreduce(sums, global, 2, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
    return std::hypot(global[0], global[1]);
  };
  auto extremes = [&](double& lowest, double& highest) {
    FieldView eps(grid.phase_dm(), model.state().fractions, false);
    for_each_owned(grid, [&](const GridIndex& c) {
      if (!grid.is_cell(c)) return;
      lowest = std::min(lowest, eps(c, 1));
      highest = std::max(highest, eps(c, 1));
    });
  };
  const double initial = amplitude(), mass0 = model.mass(1);
  AdvectedWave result{0, 1, 0, 0, 0};
  for (int step = 0; step < steps; ++step) {
    const tfm::StepReport r = model.advance(dt);
    INFO(fraction_convection << " step " << step << ": " << r.failure);
    REQUIRE(r.converged);
    result.clipped_fractions += r.clipped_fractions;
    extremes(result.lowest, result.highest);
  }
  result.amplitude_ratio = amplitude() / initial;
  result.solids_mass_change = model.mass(1) / mass0 - 1.0;
  return result;
}

}  // namespace

TEST_CASE("advected volume fractions: upwind decays by its amplification factor, a limiter keeps the wave", "[tfm][verification][convection]") {
  // Backward Euler with upwind fractions, (e_i^{n+1} - e_i^n)/dt + U (e_i^{n+1} - e_{i-1}^{n+1})/dx = 0,
  // multiplies a Fourier mode of phase theta = k dx by G = 1 / (1 + c (1 - exp(-i theta))) each
  // step (c = U dt/dx): the wave's amplitude after N steps is |G|^N, computed here by hand.
  const int cells = 40, steps = 100;
  const double courant = 0.2, theta = 2.0 * M_PI / cells;
  const double re = 1.0 + courant * (1.0 - std::cos(theta)), im = courant * std::sin(theta);
  const double upwind_expected = std::pow(1.0 / std::hypot(re, im), steps);  // 0.745
  // Backward Euler alone (exact space) would keep |1 / (1 + i c theta)|^N = 0.952 of it.
  const double time_only = std::pow(1.0 / std::hypot(1.0, courant * theta), steps);

  const AdvectedWave upwind = advect_wave("upwind", cells, courant, steps);
  CHECK(upwind.amplitude_ratio == Approx(upwind_expected).epsilon(1e-6));
  CHECK(upwind.solids_mass_change == Approx(0.0).margin(1e-10));

  const AdvectedWave superbee = advect_wave("superbee", cells, courant, steps);
  INFO("amplitude kept: upwind " << upwind.amplitude_ratio << ", superbee " << superbee.amplitude_ratio << ", time error alone "
                                 << time_only);
  // Conservative and bounded (TVD: no new extrema beyond the initial 0.1 .. 0.3)...
  CHECK(superbee.solids_mass_change == Approx(0.0).margin(1e-10));
  CHECK(superbee.lowest >= 0.1 - 1e-9);
  CHECK(superbee.highest <= 0.3 + 1e-9);
  // ...and far less diffusive: its amplitude stays near what the time error alone leaves, its
  // departure from it a fraction of upwind's (on 40 cells a wavelength upwind's spatial diffusion
  // U dx/2 is 2.5 times backward Euler's U^2 dt/2 at c = 0.2; a limited scheme's spatial error
  // is of higher order, and superbee, the most compressive limiter, squares the crests, which
  // raises the wave's first Fourier amplitude a little rather than lowering it).
  CHECK(std::abs(time_only - superbee.amplitude_ratio) < 0.25 * (time_only - upwind.amplitude_ratio));
}

TEST_CASE("a solids front the correction overshoots is clipped at zero and the step still converges", "[tfm][verification][convection]") {
  // A slab of sand (eps_s = 0.3 over a quarter of the channel, none elsewhere) carried at half a
  // cell a step with superbee fractions: the deferred correction from the previous iterate makes
  // the linearised solids correction take empty cells next to the slab's edges below zero on the
  // way (thousands of times over the run). Each is set to zero instead of failing the step, the
  // mass that adds counting in that iteration's solids residual; the steps converge, no fraction
  // ends below zero, and the solids mass is conserved to the tolerance's order. (At this tight
  // tolerance the clips of the last iterations are round-off, so the mass would hold without the
  // accounting too; what it guards is a loose tolerance's last iterate.)
  const AdvectedWave slab = advect_wave("superbee", 40, 0.5, 20, [](double x) { return x > 0.25 && x < 0.5 ? 0.3 : 0.0; });
  CHECK(slab.clipped_fractions > 0);  // the test needs the clip to happen
  CHECK(slab.lowest >= 0.0);
  CHECK(slab.highest <= 0.3 + 1e-9);
  CHECK(slab.solids_mass_change == Approx(0.0).margin(1e-9));
}

namespace {

// A suspension at eps_s = 0.3 in a periodic channel, no gravity, no friction: the solids' stress is
// the kinetic theory's alone, driven by whatever strain rate a test sets.
std::string sheared_suspension_text() {
  return R"(
[domain]
dimension = 2
length = [0.04, 0.08]
periodic = ["x"]
gravity = [0.0, 0.0]
[mesh]
cells = [4, 8]
[fluid]
density = 1000.0
viscosity = 1.0e-3
[[solids]]
diameter = 1.0e-3
density = 2650.0
restitution = 0.8
friction_angle = 30.0
[closures]
drag = "syamlal-obrien"
kinetic_theory = "syamlal-1993"
granular_temperature = "algebraic"
friction = "none"
eps_star = 0.36
[walls]
fluid = "free-slip"
solids = "free-slip"
[initial]
bed_state = "as-filled"
[[initial.regions]]
min = [0.0, 0.0]
max = [0.04, 0.08]
eps_s = [0.3]
[time]
end = 1.0
dt = 1.0e-3
)";
}
scene::Scene sheared_suspension() { return testing::parse_test_scene(sheared_suspension_text(), "sheared_suspension.toml"); }

// Simple shear u_x = gamma y of the solids on every x-face point.
void shear_solids(tfm::TwoFluidModel& model, double gamma) {
  const auto& grid = model.grid();
  FieldView u(grid.phase_dm(), model.state().velocity[0], false, true);
  for_each_owned(grid, [&](const GridIndex& g) { u(g, 1) = gamma * grid.centre(1, g[1]); });
}

}  // namespace

TEST_CASE("the algebraic granular temperature of a sheared suspension comes from its shear rate", "[tfm][verification]") {
  // Simple shear u_x = gamma y of the solids, at rest otherwise: D has only D_xy = D_yx =
  // gamma/2, so tr(D) = 0 and D:D = gamma^2/2. The local-equilibrium temperature of the cells is
  // then the kinetic-theory closure's own algebraic_temperature(state, 0, gamma^2/2), evaluated
  // here apart from the solver; a solver that saw only the normal rates would find Theta = 0.
  const scene::Scene s = sheared_suspension();
  tfm::TwoFluidModel model(PETSC_COMM_WORLD, s);
  const auto& grid = model.grid();
  const double gamma = 2.0;  // [1/s]
  shear_solids(model, gamma);
  model.update_coefficients();

  const auto kinetic_theory = closures::make_kinetic_theory(s.closures.kinetic_theory.model, s.closures.kinetic_theory.parameters);
  const auto radial = closures::make_radial_distribution(s.closures.radial_distribution.model, s.closures.radial_distribution.parameters);
  const std::vector<double> fractions{0.3}, diameters{1.0e-3};
  const double g0 = radial->g0(fractions, diameters, s.closures.eps_star, 0, 0);
  const closures::KineticTheoryState state{0.3, 0.0, 1.0e-3, 2650.0, 0.8, g0};
  const double expected = kinetic_theory->algebraic_temperature(state, 0.0, 0.5 * gamma * gamma);
  REQUIRE(expected > 0.0);

  FieldView theta(grid.phase_dm(), model.granular_temperature(), false);
  int checked = 0;
  for_each_owned(grid, [&](const GridIndex& c) {
    // Interior rows: the neighbours above and below are cells with the same linear profile, so
    // the central difference is exact.
    if (!grid.is_cell(c) || c[1] == grid.first_cell(1) || c[1] == grid.last_cell(1)) return;
    CHECK(theta(c, 1) == Approx(expected).epsilon(1e-12));
    ++checked;
  });
  CHECK(checked > 0);
}

TEST_CASE("a relaxed granular temperature moves the set fraction of the way, the kinetic stress with it", "[tfm][numerics]") {
  // The algebraic Theta grows with the shear rate: Theta_A at gamma = 2/s, Theta_B at 4/s.
  // Updating at 4/s with the granular temperature relaxed by 0.5 from the coefficients of 2/s
  // must give Theta_A + 0.5 (Theta_B - Theta_A) in every cell, and the kinetic theory's mu_s and
  // p_s at that Theta (the closure evaluated here apart from the solver); the fluid's viscosity
  // and the drag stay the closures' own.
  const scene::Scene s = sheared_suspension();
  tfm::TwoFluidModel model(PETSC_COMM_WORLD, s);
  const auto& grid = model.grid();
  auto values = [&](Vec v) {
    std::vector<double> out;
    FieldView f(grid.phase_dm(), v, false);
    for_each_owned(grid, [&](const GridIndex& c) {
      if (grid.is_cell(c)) for (int m = 0; m < grid.phases(); ++m) out.push_back(f(c, m));
    });
    return out;
  };
  shear_solids(model, 4.0);
  model.update_coefficients();
  const std::vector<double> theta_b = values(model.granular_temperature()), mu_b = values(model.coefficients().viscosity),
                            beta_b = values(model.coefficients().drag);
  shear_solids(model, 2.0);
  model.update_coefficients();
  const std::vector<double> theta_a = values(model.granular_temperature());
  shear_solids(model, 4.0);
  tfm::TwoFluidModel::CoefficientRelaxation relaxation;
  relaxation.granular_temperature = 0.5;
  model.update_coefficients(relaxation);
  const std::vector<double> theta = values(model.granular_temperature()), mu = values(model.coefficients().viscosity),
                            p_s = values(model.coefficients().solids_pressure), beta = values(model.coefficients().drag);

  const auto kinetic_theory = closures::make_kinetic_theory(s.closures.kinetic_theory.model, s.closures.kinetic_theory.parameters);
  const auto radial = closures::make_radial_distribution(s.closures.radial_distribution.model, s.closures.radial_distribution.parameters);
  const std::vector<double> fractions{0.3}, diameters{1.0e-3};
  const double g0 = radial->g0(fractions, diameters, s.closures.eps_star, 0, 0);
  REQUIRE(theta.size() == theta_a.size());
  int differing = 0;
  for (std::size_t i = 1; i < theta.size(); i += 2) {  // the solids' slots (phase 1)
    if (theta_b[i] > 1.01 * theta_a[i]) ++differing;
    const double expected_theta = theta_a[i] + 0.5 * (theta_b[i] - theta_a[i]);
    CHECK(theta[i] == Approx(expected_theta).epsilon(1e-13));
    const closures::KineticTheoryCoefficients c = kinetic_theory->coefficients({0.3, expected_theta, 1.0e-3, 2650.0, 0.8, g0});
    CHECK(mu[i] == Approx(c.mu_s).epsilon(1e-12));
    CHECK(p_s[i] == Approx(c.p_s).epsilon(1e-12));
    CHECK(mu[i - 1] == mu_b[i - 1]);  // the fluid's eps_f mu_f
    CHECK(beta[i] == beta_b[i]);
  }
  CHECK(differing > 0);  // the two shear rates give different temperatures somewhere
}

TEST_CASE("a step whose velocities change linearly in time starts from its answer when extrapolated", "[tfm][numerics]") {
  // A uniform suspension in a channel periodic along x, gravity along x: both phases fall
  // together at g (the periodic pressure has no gradient, the phases no slip), u = g t. Each
  // step's answer is u^n + g dt, which the linear extrapolation from the last two steps gives
  // exactly, so from the third step on the first outer iteration already meets the tolerance;
  // starting from u^n it does not (its momentum residual is of order dt/t). Both give u = g t.
  // Under-relaxation 1 lets a step converge in one iteration from its answer.
  const std::string text = R"(
[domain]
dimension = 2
length = [0.02, 0.02]
periodic = ["x"]
gravity = [9.81, 0.0]
[mesh]
cells = [4, 4]
[fluid]
density = 1000.0
viscosity = 1.0e-3
[[solids]]
diameter = 1.0e-3
density = 2650.0
restitution = 0.8
friction_angle = 30.0
[closures]
drag = "syamlal-obrien"
friction = "none"
eps_star = 0.36
[walls]
fluid = "free-slip"
solids = "free-slip"
[initial]
bed_state = "as-filled"
[[initial.regions]]
min = [0.0, 0.0]
max = [0.02, 0.02]
eps_s = [0.3]
[time]
end = 1.0
dt = 1.0e-3
[numerics]
tolerance = 1.0e-9
linear_tolerance = 1.0e-12
under_relaxation = { pressure = 1.0, momentum = 1.0, solids_fraction = 1.0 }
)";
  for (const bool extrapolate : {true, false}) {
    scene::Scene s = testing::parse_test_scene(text, "falling_suspension.toml");
    s.numerics.extrapolate_first_iterate = extrapolate;
    tfm::TwoFluidModel model(PETSC_COMM_WORLD, s);
    // The start-up's hydrostatic pressure follows gravity along x, which a periodic axis cannot
    // hold: start from a uniform pressure instead.
    VecSet(model.state().pressure, 0.0);
    const double dt = 1e-3;
    const int steps = 5;
    for (int step = 1; step <= steps; ++step) {
      const tfm::StepReport r = model.advance(dt);
      INFO("extrapolate " << extrapolate << ", step " << step << ": " << r.failure);
      REQUIRE(r.converged);
      if (step >= 3) {
        if (extrapolate) CHECK(r.outer_iterations == 1);
        else CHECK(r.outer_iterations > 1);
      }
    }
    // Every x-face of the interior rows, both phases; and no granular temperature anywhere,
    // the cells along the free-slip walls included (no shear against them).
    const auto& grid = model.grid();
    FieldView u(grid.phase_dm(), model.state().velocity[0], false);
    FieldView theta(grid.phase_dm(), model.granular_temperature(), false);
    int checked = 0;
    for_each_owned(grid, [&](const GridIndex& g) {
      if (!grid.is_cell(g)) return;
      for (int m = 0; m < 2; ++m) CHECK(u(g, m) == Approx(9.81 * dt * steps).epsilon(1e-9));
      // Round-off shear only: a wall row that saw the boundary cells' unset (zero) tangential
      // velocities would shear at u / (2 dy) = 5/s, for Theta of order 1e-5 m2/s2.
      CHECK(theta(g, 1) < 1e-20);
      ++checked;
    });
    CHECK(checked == 16);
  }
}

TEST_CASE("a relaxed frictional viscosity moves the set fraction of the way", "[tfm][numerics]") {
  // A dense bed (eps_f = 0.355 below eps_star = 0.36: Schaeffer's P = 1e24 (0.005)^10 = 9.8 Pa)
  // sheared at 2/s and at 4/s: mu = P sin(phi) / (2 sqrt(I2D)) halves between the two (2.4 and
  // 1.2 Pa s, below the cap). Relaxed by 0.5, the update at 4/s from the coefficients of 2/s must
  // land half way in every cell. No kinetic theory, so the frictional viscosity is all of mu.
  std::string text = sheared_suspension_text();
  auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
  };
  replace("eps_s = [0.3]", "eps_s = [0.645]");
  replace("friction = \"none\"", "friction = \"schaeffer\"");
  replace("granular_temperature = \"algebraic\"", "granular_temperature = \"none\"");
  const scene::Scene s = testing::parse_test_scene(text, "sheared_dense_bed.toml");
  tfm::TwoFluidModel model(PETSC_COMM_WORLD, s);
  const auto& grid = model.grid();
  auto solids_viscosity = [&]() {
    std::vector<double> out;
    FieldView f(grid.phase_dm(), model.coefficients().viscosity, false);
    for_each_owned(grid, [&](const GridIndex& c) {
      if (grid.is_cell(c)) out.push_back(f(c, 1));
    });
    return out;
  };
  shear_solids(model, 4.0);
  model.update_coefficients();
  const std::vector<double> mu_b = solids_viscosity();
  shear_solids(model, 2.0);
  model.update_coefficients();
  const std::vector<double> mu_a = solids_viscosity();
  shear_solids(model, 4.0);
  tfm::TwoFluidModel::CoefficientRelaxation relaxation;
  relaxation.frictional_viscosity = 0.5;
  model.update_coefficients(relaxation);
  const std::vector<double> mu = solids_viscosity();
  int halved = 0;
  for (std::size_t i = 0; i < mu.size(); ++i) {
    if (mu_b[i] == Approx(0.5 * mu_a[i]).epsilon(1e-9)) ++halved;
    CHECK(mu[i] == Approx(mu_a[i] + 0.5 * (mu_b[i] - mu_a[i])).epsilon(1e-13));
  }
  CHECK(halved > 0);  // the interior cells, where the shear is exactly gamma
}

TEST_CASE("a total-pressure inflow drives water at Bernoulli's speed, a static one without bound", "[tfm][verification][boundaries]") {
  // Water alone in a frictionless channel (free-slip walls, no sand) between a pressure inflow
  // at p0 = 50 Pa and an outflow at 0. With p0 the total pressure of water at rest upstream, the
  // steady flow has the outflow's static pressure everywhere and p0 = rho u^2 / 2 at the inlet:
  // u = sqrt(2 p0 / rho) = 0.3162 m/s. Taken as the static pressure at the inlet, p0 keeps
  // accelerating the water: u = p0 t / (rho L), with L = 0.1 m the distance between the two
  // pressures (each acting at its patch, the box's end): 2.5 m/s after 5 s, exact for backward
  // Euler, and no steady state. (Held half a cell beyond each end, the pressures would be
  // L + dx = 0.105 m apart, and the water reach 2.381 m/s.)
  const std::string text = R"(
[domain]
dimension = 2
length = [0.1, 0.01]
gravity = [0.0, 0.0]
[mesh]
cells = [20, 2]
[fluid]
density = 1000.0
viscosity = 1.0e-3
[[solids]]
diameter = 1.0e-3
density = 2650.0
restitution = 0.6
friction_angle = 30.0
[closures]
eps_star = 0.36
friction = "none"
granular_temperature = "none"
[walls]
fluid = "free-slip"
solids = "free-slip"
[[boundaries]]
name = "inlet"
type = "pressure-inflow"
side = "x-"
pressure = 50.0
pressure_reference = "gauge"
pressure_kind = "KIND"
[[boundaries]]
name = "outlet"
type = "pressure-outflow"
side = "x+"
pressure = 0.0
pressure_reference = "gauge"
[time]
end = 5.0
dt = 0.05
[numerics]
tolerance = 1.0e-9
linear_tolerance = 1.0e-12
)";
  auto speed_after = [&](const std::string& kind, double seconds) {
    std::string scene_text = text;
    scene_text.replace(scene_text.find("KIND"), 4, kind);
    const scene::Scene s = testing::parse_test_scene(scene_text, "channel_" + kind + ".toml");
    tfm::TwoFluidModel model(PETSC_COMM_WORLD, s);
    const double dt = 0.05;
    for (int step = 0; step < static_cast<int>(std::lround(seconds / dt)); ++step) {
      const tfm::StepReport r = model.advance(dt);
      INFO(kind << " step " << step << ": " << r.failure);
      REQUIRE(r.converged);
    }
    PetscReal fastest = 0;
    VecStrideMax(model.state().velocity[0], 0, nullptr, &fastest);
    return fastest;
  };
  const double bernoulli = std::sqrt(2.0 * 50.0 / 1000.0);
  // e^(-t u / L) of the start-up left after 5 s: the flow is steady to round-off.
  CHECK(speed_after("total", 5.0) == Approx(bernoulli).epsilon(1e-5));
  CHECK(speed_after("static", 5.0) == Approx(50.0 * 5.0 / (1000.0 * 0.1)).epsilon(1e-6));
}

TEST_CASE("a volume fraction out of bounds is reported with its phase, cell and value", "[tfm][numerics]") {
  // advance() fails a step whose iterate leaves the bounds with this message; here a cell of a
  // packed bed is given more solids than there is room for.
  const scene::Scene s = testing::parse_test_scene(packed_bed_scene, "packed_bed.toml");
  tfm::TwoFluidModel model(PETSC_COMM_WORLD, s);
  std::string failure;
  CHECK(model.fractions_in_bounds(&failure));
  CHECK(failure.empty());
  {
    FieldView eps(model.grid().phase_dm(), model.state().fractions, false, true);
    const GridIndex cell{model.grid().first_cell(0) + 2, model.grid().first_cell(1) + 3, 0};
    if (eps.contains(cell)) {
      eps(cell, 1) = 1.25;
      eps(cell, 0) = -0.25;
    }
  }
  REQUIRE_FALSE(model.fractions_in_bounds(&failure));
  // Cell (2, 3) of 10 mm x 5 mm cells is centred at (0.025, 0.0175) m; the fluid's fraction is
  // the one out of [0, 1] (the solids' 1.25 is not below zero).
  CHECK(failure == "a volume fraction left [0, 1]: the fluid at -0.25 in cell (2, 3) at (0.025, 0.0175) m, 1 fraction out of bounds in all");
}

TEST_CASE("a packed frictional column with its viscosity at the cap converges in a few coupled iterations a step", "[tfm][numerics]") {
  // A packed sand bed (eps_s = 0.65 over eps* = 0.36) in a 2D column, seeping up through a screen
  // in the middle of its floor at 300 Pa, below lifting it (Terzaghi's onset for the whole floor:
  // (rho_s - rho_f) eps_s g H = 1680 x 0.65 x 9.81 x 0.06 = 643 Pa): the bed rests, its strain rate is
  // nil, and Schaeffer's viscosity sits at its cap (100 Pa s) in the packed cells, where mu / h^2
  // (1.6e7 kg/(m3 s) on 5 mm cells) dwarfs the drag (2e5) and the inertia rho eps / dt (1.7e6).
  // That lateral viscous coupling is what the segregated sweep estimates locally and converges
  // slowly against (14.2 outer iterations a step here, anderson 8.7); the coupled iteration
  // solves it, taking 2.7 a step (measured 2026-12-17). The bound: at most 6 a step.
  const scene::Scene s = scene::parse_scene(R"(
[domain]
dimension = 2
length = [0.04, 0.08]
[mesh]
cells = [8, 16]
[fluid]
density = 1000.0
viscosity = 1.0e-3
[[solids]]
name = "sand"
diameter = 0.9e-3
density = 2680.0
restitution = 0.6
friction_angle = 30.0
[closures]
drag = "syamlal-obrien"
eps_star = 0.36
[[initial.regions]]
min = [0.0, 0.0]
max = [0.04, 0.06]
eps_s = [0.65]
[[boundaries]]
name = "inlet"
type = "pressure-inflow"
side = "y-"
x_range = [0.015, 0.025]
pressure = 300.0
pressure_reference = "excess"
solids_pass = false
[[boundaries]]
name = "top"
type = "pressure-outflow"
side = "y+"
pressure = 0.0
pressure_reference = "gauge"
[time]
end = 0.02
dt = 1.0e-3
[numerics]
tolerance = 1.0e-4
coupling = "coupled"
)", "packed_column.toml");
  tfm::TwoFluidModel model(PETSC_COMM_WORLD, s);
  int most = 0, total = 0;
  for (int step = 0; step < 20; ++step) {
    const tfm::StepReport report = model.advance(1e-3);
    REQUIRE(report.converged);
    most = std::max(most, report.outer_iterations);
    total += report.outer_iterations;
  }
  CAPTURE(most, total);
  CHECK(most <= 6);
  // The viscosity at its cap in the packed cells below the bed's top layer: the regime the bound
  // is about. (The bed creeps at 1e-5 m/s as the seepage relieves its load: strain rates of
  // 1e-3/s, a thousandth of what would bring Schaeffer's viscosity below the cap.)
  const auto& grid = model.grid();
  FieldView mu(grid.phase_dm(), model.coefficients().viscosity, false);
  int capped = 0, packed = 0;
  for_each_owned(grid, [&](const GridIndex& c) {
    if (!grid.is_cell(c) || grid.centre(1, c.j()) > 0.05) return;
    ++packed;
    if (mu(c, 1) == Approx(100.0).epsilon(1e-6)) ++capped;  // the creep's kinetic viscosity adds less
  });
  CHECK(packed > 0);
  CHECK(capped == packed);
}
