// Which fluid cells a sphere's volume belongs to (centroid, divided and smooth void fraction).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "quicksand/coupling/particle_cells.hpp"

using namespace quicksand;
using coupling::CellLayout;
using coupling::ParticleCells;

namespace {

// Uniform cells of `width` along each axis, `cells` of them.
scene::Mesh uniform_mesh(std::array<int, 3> cells, double width) {
  scene::Mesh mesh;
  for (std::size_t a = 0; a < 3; ++a) {
    auto& axis = mesh.axes[a];
    for (int i = 0; i <= cells[a]; ++i) axis.nodes.push_back(i * width);
    axis.zones.push_back({cells[a] * width, cells[a], 1.0});
  }
  return mesh;
}

struct Cloud {
  std::vector<Eigen::Vector3d> centre;
  std::vector<double> r;
  void add(double px, double py, double pz, double pr) {
    centre.emplace_back(px, py, pz);
    r.push_back(pr);
  }
  coupling::Spheres spheres() const { return {centre, r}; }
};

// Volume of a sphere of radius R beyond a plane at signed distance h from its centre, over the
// sphere's volume: the cap (R - h)^2 (2R + h) pi/3 for h >= 0 (and its complement for h < 0).
double beyond_plane(double h, double R) {
  const double a = std::abs(h);
  const double cap = (R - a) * (R - a) * (2.0 * R + a) / (4.0 * R * R * R);
  return h >= 0 ? cap : 1.0 - cap;
}

}  // namespace

TEST_CASE("centroid void fraction: the whole sphere to the cell of its centre", "[coupling]") {
  const CellLayout layout(uniform_mesh({4, 4, 4}, 4e-3), {false, false, false});
  Cloud cloud;
  cloud.add(3.9e-3, 5e-3, 15e-3, 0.5e-3);  // straddles the x face at 4 mm
  ParticleCells cells;
  cells.update(layout, cloud.spheres(), scene::VoidFraction::centroid);
  REQUIRE(cells.cells_of(0).size() == 1);
  CHECK(cells.cells_of(0)[0] == (3 * 4 + 1) * 4 + 0);  // i = 0, j = 1, k = 3
  CHECK(cells.shares_of(0)[0] == 1.0);
}

TEST_CASE("divided void fraction: the share beyond a face follows the spherical cap", "[coupling]") {
  // A sphere of radius R centred at distance h from the face x = 4 mm, for h over the whole
  // sphere: the share in the cell beyond is the cap's volume fraction. The 100-point rule's
  // share is a multiple of 0.01, and scanning every plane position its worst departure from the
  // cap is 0.034 of the sphere (the rule's construction says so), so that is the tolerance;
  // the centroid method's error would be up to 0.5.
  const CellLayout layout(uniform_mesh({2, 1, 1}, 4e-3), {false, false, false});
  const double R = 0.6e-3;
  double worst = 0;
  for (int step = -40; step <= 40; ++step) {
    const double h = R * step / 40.0;  // signed distance of the face beyond the centre
    Cloud cloud;
    cloud.add(4e-3 - h, 2e-3, 2e-3, R);
    ParticleCells cells;
    cells.update(layout, cloud.spheres(), scene::VoidFraction::divided);
    double share_beyond = 0;
    for (std::size_t e = 0; e < cells.cells_of(0).size(); ++e)
      if (cells.cells_of(0)[e] == 1) share_beyond += cells.shares_of(0)[e];
    worst = std::max(worst, std::abs(share_beyond - beyond_plane(h, R)));
  }
  CAPTURE(worst);
  CHECK(worst <= 0.035);
  CHECK(worst > 0.0);  // the rule is an approximation: a zero would mean the cut was not sampled
}

TEST_CASE("divided void fraction conserves each sphere's volume: faces, corners, periodic sides and walls", "[coupling]") {
  // 4 mm cells, x periodic; spheres in a cell, across a face, at a corner of eight cells, across
  // the periodic side, and pressed 0.2 mm into the wall at z = 0.
  const CellLayout layout(uniform_mesh({4, 4, 4}, 4e-3), {true, false, false});
  Cloud cloud;
  cloud.add(2e-3, 2e-3, 2e-3, 0.5e-3);
  cloud.add(4.1e-3, 6e-3, 6e-3, 0.7e-3);
  cloud.add(8e-3, 8e-3, 8e-3, 0.9e-3);
  cloud.add(0.1e-3, 6e-3, 6e-3, 0.7e-3);
  cloud.add(10e-3, 10e-3, 0.4e-3, 0.6e-3);
  ParticleCells cells;
  cells.update(layout, cloud.spheres(), scene::VoidFraction::divided);
  std::vector<double> volume(cloud.r.size());
  for (std::size_t p = 0; p < volume.size(); ++p) volume[p] = 4.0 / 3.0 * M_PI * std::pow(cloud.r[p], 3);
  std::vector<double> solids(layout.cell_count(), 0.0);
  cells.deposit(volume, solids);
  const double total = std::accumulate(volume.begin(), volume.end(), 0.0);
  CHECK(std::accumulate(solids.begin(), solids.end(), 0.0) == Approx(total).epsilon(1e-14));
  for (std::size_t p = 0; p < volume.size(); ++p) {
    const auto shares = cells.shares_of(p);
    CHECK(std::accumulate(shares.begin(), shares.end(), 0.0) == Approx(1.0).epsilon(1e-14));
  }
  CHECK(cells.cells_of(0).size() == 1);  // wholly inside its cell: not sampled
  CHECK(cells.cells_of(1).size() == 2);
  CHECK(cells.cells_of(2).size() == 8);
  // Across the periodic side: part of it in the last cell along x (i = 3), the rest in i = 0.
  const auto periodic = cells.cells_of(3);
  REQUIRE(periodic.size() == 2);
  CHECK(((periodic[0] % 4 == 0 && periodic[1] % 4 == 3) || (periodic[0] % 4 == 3 && periodic[1] % 4 == 0)));
  // Into the wall: all of it in the cells of the lowest layer (k = 0).
  for (std::size_t c : cells.cells_of(4)) CHECK(c / 16 == 0);
}

TEST_CASE("smooth void fraction: the share beyond a face is the spherical cap's, and moves continuously", "[coupling]") {
  // The same scan as the divided rule's above: here the share is the cap's volume fraction to
  // round-off at every position, and a step of R/400 moves it by at most the cap's largest slope
  // (3/4 of the sphere per radius, at the centre) times the step, where the 100-point rule jumps
  // by 0.01 as a sample point crosses.
  const CellLayout layout(uniform_mesh({2, 1, 1}, 4e-3), {false, false, false});
  const double R = 0.6e-3;
  double worst = 0, largest_step = 0, last = -1;
  for (int step = -400; step <= 400; ++step) {
    const double h = R * step / 400.0;
    Cloud cloud;
    cloud.add(4e-3 - h, 2e-3, 2e-3, R);
    ParticleCells cells;
    cells.update(layout, cloud.spheres(), scene::VoidFraction::smooth);
    double share_beyond = 0, total = 0;
    for (std::size_t e = 0; e < cells.cells_of(0).size(); ++e) {
      total += cells.shares_of(0)[e];
      if (cells.cells_of(0)[e] == 1) share_beyond += cells.shares_of(0)[e];
    }
    CHECK(total == Approx(1.0).epsilon(1e-14));
    worst = std::max(worst, std::abs(share_beyond - beyond_plane(h, R)));
    if (last >= 0) largest_step = std::max(largest_step, std::abs(share_beyond - last));
    last = share_beyond;
  }
  CHECK(worst <= 1e-14);
  CHECK(largest_step <= 0.75 / 400.0 * (1.0 + 1e-9));
  CHECK(coupling::sphere_fraction_below(0.0) == 0.5);
  CHECK(coupling::sphere_fraction_below(-0.5) == Approx(0.15625).epsilon(1e-15));  // (1/2)^2 (5/2) / 4
  CHECK(coupling::sphere_fraction_below(-2.0) == 0.0);
  CHECK(coupling::sphere_fraction_below(2.0) == 1.0);
}

TEST_CASE("smooth void fraction of a disc: the share beyond a face is the circular segment's, across x and z", "[coupling][discs]") {
  // A disc (axis along y) of radius R centred h before the face x = 4 mm, then the face z = 4 mm:
  // the share beyond is the segment's area over the disc's, (acos(t) - t sqrt(1 - t^2)) / pi with
  // t = h / R (for h >= 0), computed here from that formula, not the code's asin form.
  const CellLayout layout(uniform_mesh({2, 1, 2}, 4e-3), {false, false, false});
  const double R = 0.6e-3;
  double worst = 0;
  for (int step = -40; step <= 40; ++step) {
    const double h = R * step / 40.0, t = std::abs(h) / R;
    const double segment = (std::acos(t) - t * std::sqrt(1.0 - t * t)) / M_PI;
    const double beyond = h >= 0 ? segment : 1.0 - segment;
    for (int axis : {0, 2}) {
      Cloud cloud;
      cloud.add(axis == 0 ? 4e-3 - h : 2e-3, 2e-3, axis == 2 ? 4e-3 - h : 2e-3, R);
      ParticleCells cells;
      cells.update(layout, cloud.spheres(), scene::VoidFraction::smooth, std::numeric_limits<double>::infinity(), {}, true);
      const std::size_t far_cell = axis == 0 ? 1 : 2;  // i = 1 or k = 1
      double share_beyond = 0, total = 0;
      for (std::size_t e = 0; e < cells.cells_of(0).size(); ++e) {
        total += cells.shares_of(0)[e];
        if (cells.cells_of(0)[e] == far_cell) share_beyond += cells.shares_of(0)[e];
      }
      CHECK(total == Approx(1.0).epsilon(1e-14));
      worst = std::max(worst, std::abs(share_beyond - beyond));
    }
  }
  CHECK(worst <= 1e-13);
  CHECK(coupling::disc_fraction_below(0.0) == Approx(0.5).epsilon(1e-15));
  CHECK(coupling::disc_fraction_below(-2.0) == 0.0);
  CHECK(coupling::disc_fraction_below(2.0) == 1.0);
  // Discs are not sampled by points: the divided rule is refused for them.
  Cloud one;
  one.add(2e-3, 2e-3, 2e-3, R);
  ParticleCells cells;
  CHECK_THROWS_WITH(cells.update(layout, one.spheres(), scene::VoidFraction::divided, std::numeric_limits<double>::infinity(), {}, true),
                    Catch::Contains("for discs the smooth or the centroid method"));
}

TEST_CASE("smooth void fraction: the product of the axes' shares at a corner, across a periodic side and into a wall", "[coupling]") {
  // 4 mm cells, x periodic. At the corner of eight cells, centred on it, each cell holds an
  // eighth (the product's (1/2)^3; the exact overlap is an eighth too, by symmetry). Across the
  // periodic side at x = 0, 0.1 mm past it: the cap beyond x = 0 lies in the last cell along x.
  // Pressed 0.2 mm into the wall at z = 0: all of it in the lowest layer.
  const CellLayout layout(uniform_mesh({4, 4, 4}, 4e-3), {true, false, false});
  Cloud cloud;
  cloud.add(8e-3, 8e-3, 8e-3, 0.9e-3);
  cloud.add(0.1e-3, 6e-3, 6e-3, 0.7e-3);
  cloud.add(10e-3, 10e-3, 0.4e-3, 0.6e-3);
  ParticleCells cells;
  cells.update(layout, cloud.spheres(), scene::VoidFraction::smooth);
  REQUIRE(cells.cells_of(0).size() == 8);
  for (double share : cells.shares_of(0)) CHECK(share == Approx(0.125).epsilon(1e-14));
  const auto periodic = cells.cells_of(1);
  REQUIRE(periodic.size() == 2);
  for (std::size_t e = 0; e < 2; ++e) {
    const double expected = periodic[e] % 4 == 3 ? beyond_plane(0.1e-3, 0.7e-3) : 1.0 - beyond_plane(0.1e-3, 0.7e-3);
    CHECK(cells.shares_of(1)[e] == Approx(expected).epsilon(1e-13));
  }
  for (std::size_t c : cells.cells_of(2)) CHECK(c / 16 == 0);
  const auto wall = cells.shares_of(2);
  CHECK(std::accumulate(wall.begin(), wall.end(), 0.0) == Approx(1.0).epsilon(1e-14));
}

TEST_CASE("gathering from cells is the transpose of depositing to them", "[coupling]") {
  // sum_i q_i gather_i(f) = sum_c f_c deposit(q)_c for any q and f: the force the fluid receives
  // is minus the sum of the particles' forces when both go through the same shares.
  const CellLayout layout(uniform_mesh({3, 3, 3}, 3e-3), {true, true, false});
  Cloud cloud;
  for (int p = 0; p < 40; ++p) cloud.add(0.23e-3 * p, 0.37e-3 * p, 0.21e-3 * p + 0.5e-3, 0.4e-3 + 0.01e-3 * p);
  ParticleCells cells;
  cells.update(layout, cloud.spheres(), scene::VoidFraction::divided);
  std::vector<double> q(40), f(layout.cell_count()), deposited(layout.cell_count(), 0.0);
  for (std::size_t p = 0; p < q.size(); ++p) q[p] = 1.0 + 0.1 * static_cast<double>(p);
  for (std::size_t c = 0; c < f.size(); ++c) f[c] = std::sin(static_cast<double>(c));
  cells.deposit(q, deposited);
  double by_particles = 0, by_cells = 0;
  for (std::size_t p = 0; p < q.size(); ++p) by_particles += q[p] * cells.gather(p, f);
  for (std::size_t c = 0; c < f.size(); ++c) by_cells += f[c] * deposited[c];
  CHECK(by_particles == Approx(by_cells).epsilon(1e-13));
}

TEST_CASE("fluid cells narrower than two particle diameters get a warning that names the ratio", "[coupling]") {
  auto scene_with = [](const std::string& cells) {
    return scene::parse_scene(R"(
model = "cfd-dem"
[domain]
dimension = 3
length = [0.012, 0.012, 0.024]
periodic = ["x", "y"]
[mesh]
cells = )" + cells + R"(
[fluid]
density = 1000.0
viscosity = 1.0e-3
[[solids]]
diameter = 1.0e-3
density = 2650.0
restitution = 0.6
friction_angle = 30.0
[solids.size_distribution]
sieve_diameters = [0.6e-3, 1.0e-3, 1.8e-3]
mass_fractions = [0.5, 0.5]
[solids.dem]
youngs_modulus = 8.0e6
poisson_ratio = 0.3
friction_coefficient = 0.5
[closures]
drag = "di-felice"
contact = "hertz-mindlin"
eps_star = 0.4
[time]
end = 1.0
dt = 1.0e-3
)",
                              "cells.toml");
  };
  // 4 mm cells and a top sieve of 1.8 mm: 2.22 diameters, within the rule.
  const coupling::CellSizeCheck wide = coupling::check_cell_size(scene_with("[3, 3, 6]"));
  CHECK(wide.smallest_cell == Approx(4e-3));
  CHECK(wide.largest_diameter == 1.8e-3);
  CHECK(wide.ratio() == Approx(4.0 / 1.8));
  CHECK(wide.warning("cells.toml").empty());
  // 3 mm cells along z: 1.67 diameters, warned of, the file and the figures named.
  const coupling::CellSizeCheck narrow = coupling::check_cell_size(scene_with("[3, 3, 8]"));
  CHECK(narrow.ratio() == Approx(3.0 / 1.8));
  const std::string warning = narrow.warning("cells.toml");
  CHECK_THAT(warning, Catch::Contains("cells.toml") && Catch::Contains("1.67") && Catch::Contains("0.0018"));
}

TEST_CASE("divided void fraction: each sample point in the cell that cell_of finds for it, on graded, periodic and walled axes",
          "[coupling]") {
  // The fast path finds a sample point's cell by comparing it with its sphere's faces; the
  // reference asks cell_of for every point. Spheres everywhere, larger and smaller than cells,
  // across periodic sides and pressed into walls.
  scene::Mesh mesh = uniform_mesh({3, 4, 5}, 2e-3);
  mesh.axes[2].nodes = {0.0, 1e-3, 2.5e-3, 4.5e-3, 7e-3, 10e-3};  // graded
  const CellLayout layout(mesh, {true, false, false});
  Cloud cloud;
  std::uint64_t state = 12345;
  auto uniform = [&](double low, double high) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return low + (high - low) * static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  for (int k = 0; k < 400; ++k)
    cloud.add(uniform(-2e-3, 8e-3), uniform(-0.5e-3, 8.5e-3), uniform(-0.5e-3, 10.5e-3), uniform(0.2e-3, k % 10 == 0 ? 2.2e-3 : 0.9e-3));
  ParticleCells cells;
  cells.update(layout, cloud.spheres(), scene::VoidFraction::divided);
  const auto& points = ParticleCells::divided_points();
  for (std::size_t p = 0; p < cloud.r.size(); ++p) {
    std::vector<double> expected(layout.cell_count(), 0.0);
    for (const auto& offset : points) {
      const std::array<double, 3> x{cloud.centre[p].x() + cloud.r[p] * offset[0], cloud.centre[p].y() + cloud.r[p] * offset[1],
                                    cloud.centre[p].z() + cloud.r[p] * offset[2]};
      expected[layout.cell_of(x)] += 1.0 / static_cast<double>(points.size());
    }
    std::vector<double> found(layout.cell_count(), 0.0);
    for (std::size_t n = 0; n < cells.cells_of(p).size(); ++n) found[cells.cells_of(p)[n]] += cells.shares_of(p)[n];
    bool same = true;
    for (std::size_t c = 0; c < found.size(); ++c) same = same && std::abs(found[c] - expected[c]) < 1e-12;
    CAPTURE(p, cloud.centre[p].transpose(), cloud.r[p]);
    REQUIRE(same);
  }
}
