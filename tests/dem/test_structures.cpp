// Rigid structures from the scene ([[dem.structures]]): seed 002's box-shell of clumped spheres,
// laid out as the hand count says, and set on a settled bed that then carries its weight.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "../support/seed_002_structure.hpp"
#include "quicksand/dem/from_scene.hpp"
#include "quicksand/dem/structure.hpp"
#include "quicksand/scene/scene.hpp"
#include "sand.hpp"

using namespace quicksand;
using namespace quicksand::dem;

using testing::seed_002_structure;

TEST_CASE("seed 002's structure as a box shell: the hand count, the spacings, the density", "[dem][structures]") {
  const scene::Structure structure = seed_002_structure();
  const StructureSpheres shell = box_shell(structure);
  // The base: (0.05 - 0.002) / 0.001 = 48 intervals along x and y, 49 x 49 spheres. The walls:
  // 24 intervals of 2 mm along x and y, a ring of 2 (24 + 24) = 96 spheres, in
  // ceil((0.065 - 0.002) / 0.002) = ceil(31.5) = 32 layers 0.063 / 32 = 1.96875 mm apart.
  CHECK(shell.centres.size() == 49u * 49u + 32u * 96u);
  CHECK(shell.radius == 1e-3);
  CHECK(shell.base_spacing_x == Approx(1e-3).epsilon(1e-12));
  CHECK(shell.base_spacing_y == Approx(1e-3).epsilon(1e-12));
  CHECK(shell.wall_spacing_x == Approx(2e-3).epsilon(1e-12));
  CHECK(shell.wall_spacing_z == Approx(0.063 / 32).epsilon(1e-12));
  // rho = M / (N 4/3 pi r^3) = 0.325 / (5,473 x 4.18879e-9 m3) = 14,176 kg/m3 (the seed's 12,922 for
  // its 5,764 spheres and 0.312 kg).
  CHECK(shell.density == Approx(0.325 / (5473 * 4.0 / 3.0 * std::numbers::pi * 1e-9)).epsilon(1e-12));
  CHECK(shell.density == Approx(14176.0).epsilon(1e-4));
  // Every sphere inside the box, the outermost touching its faces; the base at the bottom.
  std::array<double, 3> low{1, 1, 1}, high{0, 0, 0};
  long base = 0;
  for (const Vector3& x : shell.centres)
    for (int a = 0; a < 3; ++a) {
      low[static_cast<std::size_t>(a)] = std::min(low[static_cast<std::size_t>(a)], x[a] - shell.radius);
      high[static_cast<std::size_t>(a)] = std::max(high[static_cast<std::size_t>(a)], x[a] + shell.radius);
      if (a == 2 && std::abs(x[a] - (structure.box.min[2] + shell.radius)) < 1e-12) ++base;
    }
  for (int a = 0; a < 3; ++a) {
    CHECK(low[static_cast<std::size_t>(a)] == Approx(structure.box.min[a]).margin(1e-12));
    CHECK(high[static_cast<std::size_t>(a)] == Approx(structure.box.max[a]).margin(1e-12));
  }
  CHECK(base == 49 * 49);
  // A span of a whole number of spacings takes that number, not one more.
  scene::Structure whole = structure;
  whole.box.max[2] = whole.box.min[2] + 0.066;  // (0.066 - 0.002) / 0.002 = 32 exactly
  CHECK(box_shell(whole).centres.size() == 49u * 49u + 32u * 96u);
  CHECK(box_shell(whole).wall_spacing_z == Approx(2e-3).epsilon(1e-12));
}

TEST_CASE("a sphere reaches into a box when it is nearer to it than its radius", "[dem][structures]") {
  const scene::Box box{{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}};
  CHECK(reaches_into(box, Vector3(0.5, 0.5, 0.5), 0.1));
  CHECK(reaches_into(box, Vector3(0.5, 0.5, 1.05), 0.1));
  CHECK_FALSE(reaches_into(box, Vector3(0.5, 0.5, 1.15), 0.1));
  // Beyond an edge: the distance to the edge, sqrt(0.08^2 + 0.08^2) = 0.113.
  CHECK_FALSE(reaches_into(box, Vector3(1.08, 1.08, 0.5), 0.1));
  CHECK(reaches_into(box, Vector3(1.06, 1.06, 0.5), 0.1));
}

TEST_CASE("a structure set on a settled bed rests on it, and the box carries bed and structure", "[dem][structures][packing]") {
  const std::filesystem::path file = std::filesystem::path(QUICKSAND_SOURCE_DIR) / "tests" / "data" / "structure_on_bed.toml";
  const scene::Scene scene = scene::load_scene(file);
  const std::filesystem::path packing_file = std::filesystem::temp_directory_path() / "quicksand_test_structure_packing.txt";
  std::filesystem::remove(packing_file);
  const ScenePacking packing = scene_packing(scene, packing_file);
  std::filesystem::remove(packing_file);
  const Particles& p = packing.particles;

  // The structure: its 7 x 7 base and 2 layers of a 12-sphere ring (box_shell), 5 g in all.
  const std::vector<Clump> clumps = structure_clumps(scene, p);
  REQUIRE(clumps.size() == 1);
  CHECK(clumps[0].members.size() == 7u * 7u + 2u * 12u);
  const RigidBodyMass body = sphere_sum_mass(p, clumps[0].members);
  CHECK(body.mass == Approx(0.005).epsilon(1e-12));

  // The box's push at rest (the floor's, and the side walls' friction): the buoyant weight of
  // every sphere in still water, sum (rho - rho_f) V g, the grains' and the structure's. The
  // packing settles under g' = g (1 - rho_f / rho_s) with the structure's spheres at rho' =
  // (rho - rho_f) / (1 - rho_f / rho_s); run on so, the walls' vertical force averaged over T differs
  // from that weight by the change of the bodies' vertical momentum over T, at most
  // 2 sqrt(2 M E) / T (Cauchy-Schwarz, E the largest kinetic energy on the way, M their mass).
  const double g = 9.81, rho_f = scene.fluid.density, buoyancy = 1.0 - rho_f / scene.solids[0].density;
  Particles settling = p;
  double buoyant_weight = 0.0, total_mass = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double volume = 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3);
    buoyant_weight += (p.mass[i] - rho_f * volume) * g;
    if (p.material[i] == structure_material(scene, 0)) {
      settling.mass[i] = (p.mass[i] - rho_f * volume) / buoyancy;
      settling.inertia[i] = 0.4 * settling.mass[i] * p.radius[i] * p.radius[i];
    }
    total_mass += settling.mass[i];
  }
  DemSettings settings = dem_settings(scene);
  settings.gravity *= buoyancy;
  DemEngine engine(settings, settling, clumps);
  const auto [walls_force, bound] = dem_test::walls_carry(engine, 8000, total_mass);
  CAPTURE(walls_force, buoyant_weight, bound);
  CHECK(std::abs(walls_force - buoyant_weight) <= bound);
  CHECK(bound < 0.01 * buoyant_weight);
  // The structure lies on grains, not on the floor: its lowest sphere is above a grain's diameter.
  double lowest = 1.0;
  for (std::size_t m : clumps[0].members) lowest = std::min(lowest, p.position[m].z() - p.radius[m]);
  CHECK(lowest > scene.solids[0].diameter);
}
