// The start-up state of a two-fluid run: regions, hydrostatic pressure and the packed bed that
// carries its own buoyant weight (tfm-numerics.md section 7). Expected values come from the
// scene's numbers by hand, by an independent bisection of each cell's balance, and from the
// closed-form (series) solution of the continuous column.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "quicksand/scene/scene.hpp"
#include "quicksand/fluid/initial_state.hpp"

using namespace quicksand;
using Catch::Matchers::Contains;

namespace {

constexpr double A = 1e24;         // Pa, Schaeffer's default
constexpr double n = 10.0;         // Schaeffer's default
constexpr double eps_star = 0.36;  // the scenes' packing porosity
constexpr double g = 9.81;
constexpr double rho_f = 1000.0;
constexpr double rho_s = 2650.0;

// A scene from its parts; the defaults are a 2D column 1 cell wide, 0.3 m high, 40 rows whose
// height shrinks fourfold towards the top, sand filled at eps_s = 0.6 up to y = 0.2 m.
struct SceneText {
  std::string domain = "dimension = 2\nlength = [0.01, 0.3]\n";
  std::string mesh = "[mesh.x]\nzones = [{ length = 0.01, cells = 1 }]\n"
                     "[mesh.y]\nzones = [{ length = 0.3, cells = 40, grading = 0.25 }]\n";
  std::string solids = "[[solids]]\nname = \"sand\"\ndiameter = 0.9e-3\ndensity = 2650.0\nrestitution = 0.6\nfriction_angle = 30.0\n";
  std::string closures = "friction = \"schaeffer\"\neps_star = 0.36\n";
  std::string initial = "bed_state = \"equilibrium\"\n"
                        "[[initial.regions]]\nname = \"bed\"\nmin = [0.0, 0.0]\nmax = [0.01, 0.2]\neps_s = [0.6]\n";
  std::string boundaries;

  scene::Scene parse() const {
    const std::string text = "[domain]\n" + domain + mesh + "[fluid]\ndensity = 1000.0\nviscosity = 1.0e-3\n" + solids +
                             "[closures]\n" + closures + "[initial]\n" + initial + boundaries +
                             "[time]\nend = 1.0\ndt = 1.0e-4\n";
    return scene::parse_scene(text, "column.toml");
  }
};

std::vector<double> centres(const std::vector<double>& nodes) {
  std::vector<double> c;
  for (std::size_t i = 0; i + 1 < nodes.size(); ++i) c.push_back(0.5 * (nodes[i] + nodes[i + 1]));
  return c;
}

// The solids fraction s that carries `load_top` on the cell's top face plus the cell's upper half:
// A (s - s_star)^n = load_top + s k, k = (rho_s - rho_f) g h / 2, found by bisection on
// [s_star, 1] (the left side is 0 < the load at s_star, at 1 it is A 0.64^10 ~ 1e22 Pa > any load).
double bisect_cell(double load_top, double k) {
  const double s_star = 1.0 - eps_star;
  double lo = s_star, hi = 1.0;
  for (int pass = 0; pass < 200; ++pass) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (A * std::pow(mid - s_star, n) < load_top + mid * k ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The continuous column: with P = A u^n, u = eps_star - eps_f, dP/dzeta = (rho_s - rho_f) g (s_star + u)
// integrates to the depth below the bed top
//   zeta(u) = n A / (drho g) int_0^u v^(n-1) / (s_star + v) dv
//           = n A / (drho g s_star) sum_j (-u / s_star)^j u^n / (n + j),
// a series that converges fast for u << s_star (u / s_star ~ 0.02 here).
double continuum_depth(double u, double drho) {
  const double s_star = 1.0 - eps_star;
  double sum = 0.0, power = std::pow(u, n);
  for (int j = 0; j < 60; ++j) {
    sum += power / (n + j);
    power *= -u / s_star;
  }
  return n * A / (drho * g * s_star) * sum;
}

// The continuous solids pressure at a depth zeta below the bed top: invert zeta(u) by bisection.
double continuum_pressure(double zeta, double drho) {
  double lo = 0.0, hi = eps_star;
  for (int pass = 0; pass < 200; ++pass) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (continuum_depth(mid, drho) < zeta ? lo : hi) = mid;
  }
  return A * std::pow(0.5 * (lo + hi), n);
}

// The rows of column (i, k) along y, from the top down, that hold solids.
struct Column {
  std::vector<std::size_t> cells;  // from the top down
  std::vector<double> heights;
  std::vector<double> centres_y;
};

Column bed_rows(const scene::Scene& s, const InitialState& state, int i = 0, int k = 0) {
  Column column;
  const auto& y = s.mesh.axes[1].nodes;
  const auto cy = centres(y);
  for (int j = state.cells[1] - 1; j >= 0; --j) {
    const std::size_t c = state.index(i, j, k);
    if (state.eps_s[0][c] <= 0.0) continue;
    column.cells.push_back(c);
    column.heights.push_back(y[static_cast<std::size_t>(j) + 1] - y[static_cast<std::size_t>(j)]);
    column.centres_y.push_back(cy[static_cast<std::size_t>(j)]);
  }
  return column;
}

}  // namespace

TEST_CASE("a graded column compresses to carry its buoyant weight, cell by cell", "[initial-state]") {
  const scene::Scene s = SceneText{}.parse();
  const InitialState state = initial_state(s);
  REQUIRE(state.cells == std::array<int, 3>{1, 40, 1});
  REQUIRE(state.eps_s.size() == 1);
  const double drho = rho_s - rho_f;
  const auto& y = s.mesh.axes[1].nodes;
  const auto cy = centres(y);
  const Column bed = bed_rows(s, state);
  REQUIRE(bed.cells.size() > 10);
  const double bed_top = bed.centres_y.front() + 0.5 * bed.heights.front();

  SECTION("clear water above the bed: no solids, no solids pressure") {
    int above = 0;
    for (int j = 0; j < 40; ++j)
      if (cy[static_cast<std::size_t>(j)] > 0.2) {
        ++above;
        CHECK(state.eps_s[0][state.index(0, j, 0)] == 0.0);
        CHECK(state.eps_f[state.index(0, j, 0)] == 1.0);
        CHECK(state.p_s[state.index(0, j, 0)] == 0.0);
      }
    CHECK(above + static_cast<int>(bed.cells.size()) == 40);
  }

  SECTION("each cell solves its own balance: an independent bisection gives the same profile") {
    double load = 0.0;
    for (std::size_t r = 0; r < bed.cells.size(); ++r) {
      const double k = drho * g * bed.heights[r] / 2;
      const double s_cell = bisect_cell(load, k);
      // Both solve the same equation to round-off; d s / d load is tiny, so eps_f agrees to ~1e-15.
      CHECK(state.eps_f[bed.cells[r]] == Approx(1.0 - s_cell).margin(1e-13));
      load += 2 * k * s_cell;
    }
  }

  SECTION("the discrete balance between neighbouring centres holds to round-off") {
    // At the top cell the load is its upper half: p_s = eps_s (rho_s - rho_f) g h / 2.
    const std::size_t top = bed.cells.front();
    CHECK(state.p_s[top] == Approx(state.eps_s[0][top] * drho * g * bed.heights.front() / 2).epsilon(1e-10));
    for (std::size_t r = 1; r < bed.cells.size(); ++r) {
      const std::size_t upper = bed.cells[r - 1], lower = bed.cells[r];
      // p_s,lower - p_s,upper = (rho_s - rho_f) g (eps_s,upper h_upper / 2 + eps_s,lower h_lower / 2)
      const double weight = drho * g * (state.eps_s[0][upper] * bed.heights[r - 1] + state.eps_s[0][lower] * bed.heights[r]) / 2;
      CHECK(state.p_s[lower] - state.p_s[upper] == Approx(weight).epsilon(1e-10));
      // and so the gradient between the centres is -eps_s (rho_s - rho_f) g with the two halves' mean eps_s.
    }
  }

  SECTION("p_s is Schaeffer's at the cell's eps_f, below eps_star everywhere, eps_star at the top") {
    double previous = 1.0;
    for (const std::size_t c : bed.cells) {
      CHECK(state.eps_f[c] < eps_star);
      CHECK(state.eps_f[c] < previous);  // denser with depth
      previous = state.eps_f[c];
      CHECK(state.p_s[c] == Approx(A * std::pow(eps_star - state.eps_f[c], n)).epsilon(1e-12));
      CHECK(state.eps_f[c] + state.eps_s[0][c] == Approx(1.0).epsilon(1e-15));
    }
    // Top cell: eps_star - eps_f = (p_s / A)^(1/n) with p_s the half cell's weight, ~26 Pa here:
    // (26 / 1e24)^(1/10) ~ 0.0057, and it closes like h^(1/10) as the top cell shrinks.
    const std::size_t top = bed.cells.front();
    const double gap = std::pow(state.eps_s[0][top] * drho * g * bed.heights.front() / 2 / A, 1 / n);
    CHECK(eps_star - state.eps_f[top] == Approx(gap).epsilon(1e-12));
    CHECK(eps_star - state.eps_f[top] < 0.01);
  }

  SECTION("the profile is the continuous column's to its quadrature error") {
    // The discrete load is the integral of eps_s with eps_s constant on each cell: its error is
    // at most h_max times the whole rise of eps_s over the bed (eps_s grows monotonically), so the
    // relative error of p_s at depth zeta is below h_max (s_bottom - s_star) / (s_star zeta);
    // twice that allows for eps_s itself being taken at the discrete load.
    double h_max = 0.0;
    for (double h : bed.heights) h_max = std::max(h_max, h);
    const double rise = state.eps_s[0][bed.cells.back()] - (1.0 - eps_star);
    for (std::size_t r = 0; r < bed.cells.size(); ++r) {
      const double zeta = bed_top - bed.centres_y[r];
      const double bound = 2 * h_max * rise / ((1.0 - eps_star) * zeta);
      CHECK(state.p_s[bed.cells[r]] == Approx(continuum_pressure(zeta, drho)).epsilon(bound));
    }
    // Deep in the bed the bound is tight enough to mean something.
    CHECK(2 * h_max * rise / ((1.0 - eps_star) * (bed_top - bed.centres_y.back())) < 2e-3);
  }

  SECTION("the bed's top stays, so the solids mass grows by the compression: mass_change") {
    double filled = 0.0, compressed = 0.0;
    double load = 0.0;
    for (std::size_t r = 0; r < bed.cells.size(); ++r) {
      const double k = drho * g * bed.heights[r] / 2;
      const double s_cell = bisect_cell(load, k);
      load += 2 * k * s_cell;
      filled += 0.6 * bed.heights[r];
      compressed += s_cell * bed.heights[r];
    }
    // (m - m_filled) / m_filled, one phase, the same cross-section everywhere
    CHECK(state.mass_change == Approx((compressed - filled) / filled).epsilon(1e-12));
    // Filled at 0.6, packed at 0.64 or more: at least 0.04 / 0.6.
    CHECK(state.mass_change > 0.04 / 0.6);
  }

  SECTION("the fluid pressure is hydrostatic from 0 at the top, exact at the centres") {
    for (int j = 0; j < 40; ++j) {
      const std::size_t c = state.index(0, j, 0);
      // p = rho_f g (H - y)
      CHECK(state.hydrostatic_pressure[c] == Approx(rho_f * g * (0.3 - cy[static_cast<std::size_t>(j)])).epsilon(1e-14));
      CHECK(state.pressure[c] == state.hydrostatic_pressure[c]);
    }
  }
}

TEST_CASE("a 3D bed under gravity along -z: every column has the 2D column's profile", "[initial-state]") {
  SceneText two;
  two.mesh = "[mesh.x]\nzones = [{ length = 0.01, cells = 1 }]\n[mesh.y]\nzones = [{ length = 0.3, cells = 12, grading = 0.5 }]\n";
  SceneText three;
  three.domain = "dimension = 3\nlength = [0.02, 0.03, 0.3]\n";
  three.mesh = "[mesh.x]\nzones = [{ length = 0.02, cells = 2 }]\n[mesh.y]\nzones = [{ length = 0.03, cells = 3 }]\n"
               "[mesh.z]\nzones = [{ length = 0.3, cells = 12, grading = 0.5 }]\n";
  three.initial = "bed_state = \"equilibrium\"\n[[initial.regions]]\nmin = [0.0, 0.0, 0.0]\nmax = [0.02, 0.03, 0.2]\neps_s = [0.6]\n";
  const InitialState a = initial_state(two.parse());
  const InitialState b = initial_state(three.parse());
  REQUIRE(b.cells == std::array<int, 3>{2, 3, 12});
  for (int k = 0; k < 12; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 2; ++i) {
        // The same arithmetic on the same heights: the same numbers.
        CHECK(b.eps_f[b.index(i, j, k)] == a.eps_f[a.index(0, k, 0)]);
        CHECK(b.p_s[b.index(i, j, k)] == a.p_s[a.index(0, k, 0)]);
        CHECK(b.pressure[b.index(i, j, k)] == Approx(a.pressure[a.index(0, k, 0)]).epsilon(1e-14));
      }
}

TEST_CASE("gravity along +x: the top is x = 0 and the columns run along x", "[initial-state]") {
  SceneText text;
  text.domain = "dimension = 2\nlength = [0.3, 0.01]\ngravity = [9.81, 0.0]\n";
  text.mesh = "[mesh.x]\nzones = [{ length = 0.3, cells = 20, grading = 3.0 }]\n[mesh.y]\nzones = [{ length = 0.01, cells = 1 }]\n";
  text.initial = "bed_state = \"equilibrium\"\n[[initial.regions]]\nmin = [0.1, 0.0]\nmax = [0.3, 0.01]\neps_s = [0.6]\n";
  const scene::Scene s = text.parse();
  const InitialState state = initial_state(s);
  const auto& x = s.mesh.axes[0].nodes;
  const auto cx = centres(x);
  const double drho = rho_s - rho_f;
  double load = 0.0;
  for (int i = 0; i < 20; ++i) {
    const std::size_t c = state.index(i, 0, 0);
    // p = rho_f g x, zero at the top x = 0
    CHECK(state.pressure[c] == Approx(rho_f * g * cx[static_cast<std::size_t>(i)]).epsilon(1e-14));
    if (cx[static_cast<std::size_t>(i)] < 0.1) {
      CHECK(state.p_s[c] == 0.0);
      continue;
    }
    const double k = drho * g * (x[static_cast<std::size_t>(i) + 1] - x[static_cast<std::size_t>(i)]) / 2;
    const double s_cell = bisect_cell(load, k);
    CHECK(state.eps_f[c] == Approx(1.0 - s_cell).margin(1e-13));
    load += 2 * k * s_cell;
  }
}

TEST_CASE("a bed below clear water below another bed: each bed starts with no load", "[initial-state]") {
  SceneText text;
  text.mesh = "[mesh.x]\nzones = [{ length = 0.01, cells = 1 }]\n[mesh.y]\nzones = [{ length = 0.3, cells = 30 }]\n";
  text.initial = "bed_state = \"equilibrium\"\n"
                 "[[initial.regions]]\nname = \"lower\"\nmin = [0.0, 0.0]\nmax = [0.01, 0.1]\neps_s = [0.6]\n"
                 "[[initial.regions]]\nname = \"upper\"\nmin = [0.0, 0.2]\nmax = [0.01, 0.25]\neps_s = [0.6]\n";
  const InitialState state = initial_state(text.parse());
  const double h = 0.01, drho = rho_s - rho_f;
  // The top cells of both beds (rows 9 and 24) carry only their own upper half.
  for (const int j : {9, 24}) {
    const std::size_t c = state.index(0, j, 0);
    CHECK(state.eps_s[0][c] == Approx(bisect_cell(0.0, drho * g * h / 2)).margin(1e-13));
    CHECK(state.p_s[c] == Approx(state.eps_s[0][c] * drho * g * h / 2).epsilon(1e-10));
  }
  for (int j = 10; j < 20; ++j) CHECK(state.eps_f[state.index(0, j, 0)] == 1.0);
  for (int j = 25; j < 30; ++j) CHECK(state.eps_f[state.index(0, j, 0)] == 1.0);
}

TEST_CASE("later regions override earlier ones, and cells outside every region are clear fluid", "[initial-state]") {
  SceneText text;
  text.domain = "dimension = 2\nlength = [0.04, 0.04]\n";
  text.mesh = "[mesh.x]\nzones = [{ length = 0.04, cells = 4 }]\n[mesh.y]\nzones = [{ length = 0.04, cells = 4 }]\n";
  text.initial = "bed_state = \"as-filled\"\n"
                 "[[initial.regions]]\nname = \"bed\"\nmin = [0.0, 0.0]\nmax = [0.04, 0.02]\neps_s = [0.5]\n"
                 "[[initial.regions]]\nname = \"pocket\"\nmin = [0.01, 0.0]\nmax = [0.02, 0.03]\neps_s = [0.3]\n";
  const InitialState state = initial_state(text.parse());
  // Row-by-row expectation (y up), x fastest: the pocket (column 1, rows 0..2) over the bed (rows 0..1).
  const double expected[4][4] = {{0.5, 0.3, 0.5, 0.5}, {0.5, 0.3, 0.5, 0.5}, {0.0, 0.3, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0}};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const std::size_t c = state.index(i, j, 0);
      CHECK(state.eps_s[0][c] == expected[j][i]);
      CHECK(state.eps_f[c] == 1.0 - expected[j][i]);
      CHECK(state.p_s[c] == 0.0);  // filled looser than eps_star: no plastic pressure
    }
  CHECK(state.mass_change == 0.0);
}

TEST_CASE("as-filled and friction = none keep the fractions, and p_s follows the fill", "[initial-state]") {
  SceneText text;
  text.mesh = "[mesh.x]\nzones = [{ length = 0.01, cells = 1 }]\n[mesh.y]\nzones = [{ length = 0.3, cells = 30 }]\n";
  SECTION("as-filled loose: p_s = 0") {
    text.initial = "bed_state = \"as-filled\"\n[[initial.regions]]\nmin = [0.0, 0.0]\nmax = [0.01, 0.2]\neps_s = [0.62]\n";
    const InitialState state = initial_state(text.parse());
    for (int j = 0; j < 20; ++j) {
      CHECK(state.eps_s[0][state.index(0, j, 0)] == 0.62);
      CHECK(state.p_s[state.index(0, j, 0)] == 0.0);
    }
    CHECK(state.mass_change == 0.0);
  }
  SECTION("as-filled denser than eps_star: Schaeffer's p_s of the fill") {
    text.initial = "bed_state = \"as-filled\"\n[[initial.regions]]\nmin = [0.0, 0.0]\nmax = [0.01, 0.2]\neps_s = [0.66]\n";
    const InitialState state = initial_state(text.parse());
    // 1e24 (0.36 - 0.34)^10 = 1e24 * 1.024e-17
    CHECK(state.p_s[state.index(0, 0, 0)] == Approx(1.024e7).epsilon(1e-9));
  }
  SECTION("friction = none: no solids pressure at all, fractions as given") {
    text.closures = "friction = \"none\"\neps_star = 0.36\n";
    text.initial = "bed_state = \"equilibrium\"\n[[initial.regions]]\nmin = [0.0, 0.0]\nmax = [0.01, 0.2]\neps_s = [0.66]\n";
    const InitialState state = initial_state(text.parse());
    for (int j = 0; j < 20; ++j) {
      CHECK(state.eps_s[0][state.index(0, j, 0)] == 0.66);
      CHECK(state.p_s[state.index(0, j, 0)] == 0.0);
    }
  }
}

TEST_CASE("a fill denser than the balance is relaxed to it", "[initial-state]") {
  // Filled at eps_s = 0.7, past eps_s* = 0.64: as filled it would carry a uniform
  // 1e24 (0.36 - 0.30)^10 = 6e11 Pa that no weight holds up. The balance relaxes it instead.
  SceneText text;
  text.mesh = "[mesh.x]\nzones = [{ length = 0.01, cells = 1 }]\n[mesh.y]\nzones = [{ length = 0.3, cells = 30 }]\n";
  text.initial = "bed_state = \"equilibrium\"\n[[initial.regions]]\nmin = [0.0, 0.0]\nmax = [0.01, 0.2]\neps_s = [0.7]\n";
  const InitialState state = initial_state(text.parse());
  const double buoyant_weight = (2650.0 - 1000.0) * 9.81;  // per unit solids fraction and height
  double load = 0.0;  // p_s at the bottom face of the cell above, summed from the bed's top down
  for (int j = 19; j >= 0; --j) {
    const std::size_t c = state.index(0, j, 0);
    CHECK(state.eps_s[0][c] < 0.7);
    CHECK(state.eps_f[c] <= 0.36);
    // The discrete balance: p_s at the centre = the load above + the cell's upper half.
    CHECK(state.p_s[c] == Approx(load + state.eps_s[0][c] * buoyant_weight * 0.005).epsilon(1e-10));
    load += state.eps_s[0][c] * buoyant_weight * 0.01;
  }
  CHECK(state.mass_change < 0.0);
}

TEST_CASE("two solid phases: the total is compressed, the shares are kept", "[initial-state]") {
  SceneText text;
  text.solids += "[[solids]]\nname = \"fine\"\ndiameter = 0.3e-3\ndensity = 2500.0\nrestitution = 0.6\nfriction_angle = 30.0\n";
  text.mesh = "[mesh.x]\nzones = [{ length = 0.01, cells = 1 }]\n[mesh.y]\nzones = [{ length = 0.3, cells = 30, grading = 0.5 }]\n";
  text.initial = "bed_state = \"equilibrium\"\n[[initial.regions]]\nmin = [0.0, 0.0]\nmax = [0.01, 0.2]\neps_s = [0.24, 0.36]\n";
  const scene::Scene s = text.parse();
  const InitialState state = initial_state(s);
  REQUIRE(state.eps_s.size() == 2);
  // The mixture's buoyant density: 0.4 (2650 - 1000) + 0.6 (2500 - 1000) = 1560 kg/m3
  const double drho = 0.4 * (2650.0 - rho_f) + 0.6 * (2500.0 - rho_f);
  const auto& y = s.mesh.axes[1].nodes;
  double load = 0.0, filled = 0.0, compressed = 0.0;
  for (int j = 29; j >= 0; --j) {
    const std::size_t c = state.index(0, j, 0);
    const double h = y[static_cast<std::size_t>(j) + 1] - y[static_cast<std::size_t>(j)];
    if (0.5 * (y[static_cast<std::size_t>(j)] + y[static_cast<std::size_t>(j) + 1]) > 0.2) continue;
    const double k = drho * g * h / 2;
    const double total = bisect_cell(load, k);
    load += 2 * k * total;
    CHECK(state.eps_s[0][c] + state.eps_s[1][c] == Approx(total).epsilon(1e-14));
    CHECK(state.eps_s[0][c] / state.eps_s[1][c] == Approx(0.24 / 0.36).epsilon(1e-14));
    CHECK(state.p_s[c] == Approx(load - k * total).epsilon(1e-10));
    filled += (2650.0 * 0.24 + 2500.0 * 0.36) * h;
    compressed += (2650.0 * 0.4 + 2500.0 * 0.6) * total * h;
  }
  CHECK(state.mass_change == Approx((compressed - filled) / filled).epsilon(1e-12));
}

TEST_CASE("the pressure is referenced to the pressure-outflow patch", "[initial-state]") {
  SceneText text;
  // Graded rows, with faces at 0.1 and 0.2 m where the side patch below ends.
  text.mesh = "[mesh.x]\nzones = [{ length = 0.01, cells = 1 }]\n[mesh.y]\nzones = [{ length = 0.1, cells = 10, grading = 1.3 },"
              " { length = 0.1, cells = 10, grading = 1.2 }, { length = 0.1, cells = 10, grading = 1.1 }]\n";
  auto check_profile = [&](double reference_y, double hydrostatic_there, double excess) {
    const scene::Scene s = text.parse();
    const InitialState state = initial_state(s);
    const auto cy = centres(s.mesh.axes[1].nodes);
    for (int j = 0; j < 30; ++j) {
      const std::size_t c = state.index(0, j, 0);
      // p_hydrostatic = p_ref + rho_f g (y_ref - y); p = p_hydrostatic + excess
      const double expected = hydrostatic_there + rho_f * g * (reference_y - cy[static_cast<std::size_t>(j)]);
      // Round-off of the sum, relative to its largest terms (they cancel near the reference).
      const double round_off = 1e-14 * (std::abs(hydrostatic_there) + std::abs(excess) + rho_f * g * 0.3);
      CHECK(state.hydrostatic_pressure[c] == Approx(expected).margin(round_off));
      CHECK(state.pressure[c] == Approx(expected + excess).margin(round_off));
    }
  };
  SECTION("gauge on the top: p there is the patch's pressure, no excess") {
    text.boundaries = "[[boundaries]]\nname = \"top\"\ntype = \"pressure-outflow\"\nside = \"y+\"\npressure = 2000.0\npressure_reference = \"gauge\"\n";
    check_profile(0.3, 2000.0, 0.0);
  }
  SECTION("excess on the top: the hydrostatic profile is zero there, the fluid carries the excess") {
    text.boundaries = "[[boundaries]]\nname = \"top\"\ntype = \"pressure-outflow\"\nside = \"y+\"\npressure = 500.0\npressure_reference = \"excess\"\n";
    check_profile(0.3, 0.0, 500.0);
  }
  SECTION("on a side parallel to gravity: referenced at the middle of the patch") {
    text.boundaries = "[[boundaries]]\nname = \"window\"\ntype = \"pressure-outflow\"\nside = \"x+\"\ny_range = [0.1, 0.2]\n"
                      "pressure = 100.0\npressure_reference = \"gauge\"\n";
    check_profile(0.15, 100.0, 0.0);
  }
  SECTION("an inflow patch sets no reference: 0 at the top") {
    text.boundaries = "[[boundaries]]\nname = \"inlet\"\ntype = \"pressure-inflow\"\nside = \"y-\"\npressure = 3000.0\npressure_reference = \"excess\"\n";
    check_profile(0.3, 0.0, 0.0);
  }
}

TEST_CASE("without gravity nothing loads the bed and the pressure is uniform", "[initial-state]") {
  SceneText text;
  text.domain = "dimension = 2\nlength = [0.01, 0.3]\ngravity = [0.0, 0.0]\n";
  text.boundaries = "[[boundaries]]\nname = \"top\"\ntype = \"pressure-outflow\"\nside = \"y+\"\npressure = 700.0\npressure_reference = \"gauge\"\n";
  const InitialState state = initial_state(text.parse());
  for (std::size_t c = 0; c < state.cell_count(); ++c) {
    CHECK(state.pressure[c] == 700.0);
    CHECK(state.p_s[c] == 0.0);
    CHECK((state.eps_s[0][c] == 0.6 || state.eps_s[0][c] == 0.0));
  }
  CHECK(state.mass_change == 0.0);
}

TEST_CASE("refused: gravity on two axes, floating solids, a periodic gravity axis", "[initial-state]") {
  SceneText text;
  SECTION("gravity on two axes") {
    text.domain = "dimension = 2\nlength = [0.01, 0.3]\ngravity = [1.0, -9.81]\n";
    // Refused with the scene (quicksand check says so too); a scene built otherwise still is here.
    CHECK_THROWS_WITH(text.parse(), Contains("[domain.gravity] [1, -9.81]: has components on two axes"));
    text.domain = "dimension = 2\nlength = [0.01, 0.3]\n";
    scene::Scene s = text.parse();
    s.domain.gravity[0] = 1.0;
    CHECK_THROWS_AS(initial_state(s), std::invalid_argument);
    CHECK_THROWS_WITH(initial_state(s), Contains("(1, -9.81)") && Contains("two axes"));
  }
  SECTION("solids lighter than water in an equilibrium bed") {
    text.solids = "[[solids]]\nname = \"cork\"\ndiameter = 1e-3\ndensity = 240.0\nrestitution = 0.6\nfriction_angle = 30.0\n";
    // Refused with the scene, before any run (quicksand check says so too).
    CHECK_THROWS_WITH(text.parse(), Contains("[solids[0].density] 240: not heavier than the fluid"));
    text.initial = "bed_state = \"as-filled\"\n[[initial.regions]]\nname = \"bed\"\nmin = [0.0, 0.0]\nmax = [0.01, 0.2]\neps_s = [0.6]\n";
    CHECK_NOTHROW(initial_state(text.parse()));
  }
  SECTION("a periodic gravity axis") {
    scene::Scene s = text.parse();
    s.domain.periodic[1] = true;
    CHECK_THROWS_WITH(initial_state(s), Contains("periodic"));
  }
}
