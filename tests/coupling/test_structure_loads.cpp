// Seed 002's water loads on a structure out of the fluid (coupling/structure_loads.hpp): the pore
// water's uplift under the base and the upstream water's hydrostatic thrust, against the
// integrals of the pressure by hand; and the spheres above a mesh's roof, which the fluid leaves out.
#include <catch2/catch.hpp>

#include <cmath>

#include "../support/seed_002_structure.hpp"
#include "quicksand/coupling/particle_cells.hpp"
#include "quicksand/coupling/structure_loads.hpp"

using namespace quicksand;
using namespace quicksand::coupling;

namespace {

using testing::seed_002_structure;

struct Placed {
  dem::Particles spheres;
  std::vector<std::size_t> member_of_shell;
};

// The shell's spheres where box_shell puts them, turned by `turn` about the base's centre.
Placed placed(const dem::StructureSpheres& shell, const Eigen::Matrix3d& turn = Eigen::Matrix3d::Identity()) {
  Placed out;
  const dem::Vector3 pivot(0.275, 0.025, 0.097);
  for (const dem::Vector3& x : shell.centres)
    out.member_of_shell.push_back(out.spheres.add_sphere(pivot + turn * (x - pivot), shell.radius, shell.density, 1));
  return out;
}

struct Sums {
  dem::Vector3 force = dem::Vector3::Zero(), moment = dem::Vector3::Zero();  // moment about the pivot
};
Sums sums(const std::vector<MemberLoad>& loads, const dem::Particles& p) {
  Sums s;
  const dem::Vector3 pivot(0.275, 0.025, 0.097);
  for (const MemberLoad& load : loads) {
    s.force += load.force;
    s.moment += (p.position[load.sphere] - pivot).cross(load.force);
  }
  return s;
}

constexpr double water_weight = 1000.0 * 981.0;  // rho_f g at 100 g [N/m3]
constexpr double ground = 0.097;

}  // namespace

TEST_CASE("the pore water's uplift on a structure's base is the pressure times the footprint, and its moment the pressure's", "[coupling][structures]") {
  const scene::Structure structure = seed_002_structure();
  const dem::StructureSpheres shell = dem::box_shell(structure);
  const Placed at = placed(shell);
  std::vector<MemberLoad> loads;
  // A uniform 5 kPa under the base, no upstream water: U = p A = 5000 x 0.05 x 0.05 = 12.5 N, up,
  // through the footprint's centre.
  structure_water_loads(structure, shell, at.member_of_shell, at.spheres, [](double, double) { return 5000.0; }, 0.0, ground,
                        water_weight, loads);
  REQUIRE(loads.size() == shell.base_count());
  Sums s = sums(loads, at.spheres);
  CHECK(s.force.z() == Approx(12.5).epsilon(1e-12));
  CHECK(std::hypot(s.force.x(), s.force.y()) < 1e-12);
  CHECK(s.moment.norm() < 1e-12);
  // Falling linearly along x from 10 kPa at the heel (x = 0.25) to 0 at the toe (x = 0.30), as
  // under seed 002's structure: U = 10,000 x 0.05 x 0.05 / 2 = 12.5 N. The base's n = 49 columns,
  // each an equal share A_c = L_x L_y / n of the footprint, sample p at their centres, spaced
  // evenly over S = L_x - d about the middle, so U is exact. The moment about the middle (along
  // y) is slope A_c sum (x_i - x_m)^2 with sum (x_i - x_m)^2 = n S^2 (n + 1) / (12 (n - 1)) for n
  // evenly spaced points: 0.1 N m, 4% below the continuous slope L_y L_x^3 / 12 = 0.104 N m as
  // the centres stand a radius inside the edges.
  loads.clear();
  structure_water_loads(structure, shell, at.member_of_shell, at.spheres, [](double x, double) { return 10000.0 * (0.30 - x) / 0.05; },
                        0.0, ground, water_weight, loads);
  s = sums(loads, at.spheres);
  CHECK(s.force.z() == Approx(12.5).epsilon(1e-12));
  const double slope = 10000.0 / 0.05, n = 49.0, span = 0.048;
  const double discrete = slope * (0.05 * 0.05 / n) * n * span * span * (n + 1.0) / (12.0 * (n - 1.0));
  CHECK(s.moment.y() == Approx(discrete).epsilon(1e-9));
  CHECK(s.moment.y() > 0.0);  // more uplift at the heel turns the structure towards the toe (about +y)
}

TEST_CASE("the upstream water's thrust on a structure's face is rho g B h^2 / 2, at a third of the depth", "[coupling][structures]") {
  const scene::Structure structure = seed_002_structure();
  const dem::StructureSpheres shell = dem::box_shell(structure);
  const double B = 0.05, H = 0.065;
  for (double depth : {0.026, 0.041, 0.08}) {
    CAPTURE(depth);
    const Placed at = placed(shell);
    std::vector<MemberLoad> loads;
    structure_water_loads(structure, shell, at.member_of_shell, at.spheres, [](double, double) { return 0.0; }, water_weight * depth,
                          ground, water_weight, loads);
    const Sums s = sums(loads, at.spheres);
    // F = rho g B integral over the face of (h - z)+ dz: h^2 / 2 below the top, H (h - H / 2) over it;
    // the bands' integrals are exact.
    const double wet = std::min(depth, H);
    const double thrust = water_weight * B * (depth * wet - 0.5 * wet * wet);
    CHECK(s.force.x() == Approx(thrust).epsilon(1e-12));
    CHECK(std::hypot(s.force.y(), s.force.z()) < 1e-12 * thrust);
    // Its moment about the ground's line under the face: the band forces act at their layer's
    // height, within half a band (1 mm) of where each band's own resultant acts; the exact moment
    // is rho g B integral of (h - z)+ z dz.
    const double exact = water_weight * B * (0.5 * depth * wet * wet - wet * wet * wet / 3.0);
    CHECK(s.moment.y() == Approx(exact).margin(0.5 * 0.063 / 32 * thrust));
  }
}

TEST_CASE("a structure's water loads turn with it", "[coupling][structures]") {
  const scene::Structure structure = seed_002_structure();
  const dem::StructureSpheres shell = dem::box_shell(structure);
  const double depth = 0.03;
  const Placed upright = placed(shell);
  std::vector<MemberLoad> loads;
  structure_water_loads(structure, shell, upright.member_of_shell, upright.spheres, [](double, double) { return 2000.0; },
                        water_weight * depth, ground, water_weight, loads);
  const Sums level = sums(loads, upright.spheres);
  // Turned by 30 degrees about the vertical: the same loads, turned (the uplift stays vertical,
  // the thrust follows the face).
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(M_PI / 6.0, dem::Vector3::UnitZ()).toRotationMatrix();
  const Placed turned = placed(shell, turn);
  loads.clear();
  structure_water_loads(structure, shell, turned.member_of_shell, turned.spheres, [](double, double) { return 2000.0; },
                        water_weight * depth, ground, water_weight, loads);
  const Sums after = sums(loads, turned.spheres);
  CHECK((after.force - turn * level.force).norm() < 1e-9 * level.force.norm());
  CHECK((after.moment - turn * level.moment).norm() < 1e-9 * level.moment.norm());
}

TEST_CASE("the fluid leaves out the spheres above a mesh's roof, and those of a structure kept out", "[coupling][structures]") {
  scene::Mesh mesh;
  for (int a = 0; a < 3; ++a) mesh.axes[static_cast<std::size_t>(a)].nodes = {0.0, 0.01, 0.02};
  const CellLayout layout(mesh, {false, false, false});
  const std::vector<Eigen::Vector3d> centres{{0.005, 0.005, 0.005}, {0.005, 0.005, 0.019}, {0.005, 0.005, 0.021}, {0.015, 0.015, 0.03}};
  const std::vector<double> radii(4, 1e-3);
  for (scene::VoidFraction method : {scene::VoidFraction::centroid, scene::VoidFraction::divided, scene::VoidFraction::smooth}) {
    ParticleCells cells;
    cells.update(layout, {centres, radii}, method, 0.02);
    CHECK(cells.in_fluid(0));
    CHECK(cells.in_fluid(1));  // its centre below the roof, its top above: all of it in the top cell
    CHECK_FALSE(cells.in_fluid(2));
    CHECK_FALSE(cells.in_fluid(3));
    std::vector<double> per_cell(layout.cell_count(), 0.0);
    cells.deposit(std::vector<double>{1.0, 1.0, 1.0, 1.0}, per_cell);
    double total = 0.0;
    for (double v : per_cell) total += v;
    CHECK(total == Approx(2.0).epsilon(1e-12));
    CHECK(cells.gather(2, per_cell) == 0.0);
    // A structure with water loads (its material kept out) is not in the fluid below the roof either.
    const std::vector<int> materials{0, 1, 0, 0};
    cells.update(layout, {centres, radii, materials}, method, 0.02, {false, true});
    CHECK(cells.in_fluid(0));
    CHECK_FALSE(cells.in_fluid(1));
  }
}
