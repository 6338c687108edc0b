// A CFD-DEM scene file read into the DEM engine's settings: the same sand as the two-fluid model.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "quicksand/closures/contact.hpp"
#include "quicksand/dem/from_scene.hpp"
#include "quicksand/dem/packing.hpp"
#include "quicksand/scene/scene.hpp"

using namespace quicksand;
using namespace quicksand::dem;

TEST_CASE("the upward seepage column's scene as DEM settings", "[dem][scene]") {
  const scene::Scene scene = scene::load_scene(std::filesystem::path(QUICKSAND_SOURCE_DIR) / "examples" / "upward_seepage_column.toml");
  const DemSettings s = dem_settings(scene);
  CHECK(s.contact_law == ContactLaw::hertz_mindlin);
  REQUIRE(s.materials.size() == 1);
  CHECK(s.materials[0].youngs_modulus == 8e6);
  CHECK(s.materials[0].poisson_ratio == 0.3);
  CHECK(s.materials[0].friction == 0.5);
  CHECK(s.materials[0].rolling_friction == 0.1);
  CHECK(s.materials[0].restitution == 0.6);
  CHECK(s.materials[0].density == 2650.0);
  CHECK(s.rolling_resistance);
  CHECK(s.domain.periodic == std::array<bool, 3>{true, true, false});
  // A wall at the bottom only: the inlet below is a screen, the outlet at the top (the whole
  // side) lets sand through.
  REQUIRE(s.walls.size() == 1);
  CHECK((s.walls[0].axis == 2 && !s.walls[0].high_side && s.walls[0].position == 0.0));
  CHECK(s.walls[0].openings.empty());
  CHECK(s.gravity.z() == Approx(-9.81));
  // Skin 0.3 (the default) of the largest sieve, 1.8 mm.
  CHECK(s.skin == Approx(0.3 * 1.8e-3));
  const SizeSampler sizes = size_sampler(scene.solids[0]);
  CHECK(sizes.smallest_diameter() == 0.57e-3);
  CHECK(sizes.largest_diameter() == 1.8e-3);

  // An engine from it takes 0.2 of the smallest sphere's Rayleigh time as its step.
  const Particles bed = insert_random(s.domain, InsertionRegion{Vector3::Zero(), Vector3(0.008, 0.008, 0.004)}, sizes,
                                      s.materials[0].density, 0, 0.2, 1);
  double smallest = 1.0;
  for (double r : bed.radius) smallest = std::min(smallest, r);
  const DemEngine engine(s, bed);
  CHECK(engine.time_step() == Approx(0.2 * closures::rayleigh_time(smallest, 2650.0, 8e6, 0.3)).epsilon(1e-12));
}

TEST_CASE("a patch that lets sand through is an opening in its wall", "[dem][scene]") {
  scene::Scene scene = scene::load_scene(std::filesystem::path(QUICKSAND_SOURCE_DIR) / "examples" / "upward_seepage_column.toml");
  // The inlet becomes a slot without a screen in the middle of the bottom, the outlet a screen.
  scene::Patch& inlet = scene.patches.at(0);
  inlet.solids_pass = true;
  inlet.range_a = {0.002, 0.006};
  inlet.range_b = {0.003, 0.005};
  scene.patches.at(1).type = scene::PatchType::velocity_inflow;
  const DemSettings s = dem_settings(scene);
  REQUIRE(s.walls.size() == 2);
  REQUIRE(s.walls[0].openings.size() == 1);
  CHECK(s.walls[1].openings.empty());
  const WallOpening& slot = s.walls[0].openings[0];
  CHECK(slot.over(Vector3(0.004, 0.004, 0.0), 2));
  CHECK_FALSE(slot.over(Vector3(0.001, 0.004, 0.0), 2));
  CHECK_FALSE(slot.over(Vector3(0.004, 0.0055, 0.0), 2));
}

TEST_CASE("a scene's packing keeps its wall springs on the run's walls, which an open side does not have", "[dem][scene][packing]") {
  // The x- side is an outflow: the bed settles in a closed box (walls x-, x+, z-, z+), and the
  // run's walls are x+, z-, z+, numbered from 0. The springs on x- go; the others are renumbered.
  const scene::Scene scene = scene::parse_scene(R"(
model = "cfd-dem"
[domain]
dimension = 3
length = [0.004, 0.004, 0.008]
periodic = ["y"]
[mesh]
cells = [2, 2, 4]
[fluid]
density = 1000.0
viscosity = 1.0e-3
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
contact = "hertz-mindlin"
eps_star = 0.4
[[initial.regions]]
min = [0.0, 0.0, 0.0]
max = [0.004, 0.004, 0.004]
eps_s = [0.6]
[[boundaries]]
name = "outlet"
type = "pressure-outflow"
side = "x-"
pressure = 0.0
pressure_reference = "gauge"
[time]
end = 0.01
dt = 1.0e-4
[dem.packing]
rest_energy = 1.0e-6
insertion_fraction = 0.2   # the x walls keep whole spheres inside: less room than periodic sides
)",
                                                "walls.toml");
  const std::vector<PlaneWall> walls = dem_settings(scene).walls;
  REQUIRE(walls.size() == 3);
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "quicksand_test_wall_springs.txt";
  std::filesystem::remove(file);
  const ScenePacking packing = scene_packing(scene, file);
  std::filesystem::remove(file);
  REQUIRE(packing.history.walls.size() > 5);
  std::array<int, 3> on_wall{};
  bool each_on_its_wall = true;
  for (const ContactHistory::WallSpring& spring : packing.history.walls) {
    REQUIRE(spring.wall >= 0);
    REQUIRE(spring.wall < 3);
    std::size_t i = 0;
    while (packing.particles.id[i] != spring.sphere) ++i;
    const PlaneWall& wall = walls[static_cast<std::size_t>(spring.wall)];
    // A sphere with a wall spring touches that wall: its centre within its radius of the plane.
    each_on_its_wall = each_on_its_wall && std::abs(packing.particles.position[i][wall.axis] - wall.position) < packing.particles.radius[i];
    ++on_wall[static_cast<std::size_t>(spring.wall)];
  }
  CHECK(each_on_its_wall);
  CHECK((walls[0].axis == 0 && walls[0].high_side));
  CHECK(on_wall[0] > 0);   // x+
  CHECK(on_wall[1] > 0);   // the floor
  CHECK(on_wall[2] == 0);  // the lid, far above the bed
}

TEST_CASE("the levee's scene as DEM settings: headroom above the mesh, the structure's material", "[dem][scene][structures]") {
  const scene::Scene scene = scene::load_scene(std::filesystem::path(QUICKSAND_SOURCE_DIR) / "examples" / "levee_piping_100g.toml");
  const DemSettings s = dem_settings(scene);
  // The DEM's box is the deposit's 0.097 m and the 0.075 m of headroom above it.
  CHECK(s.domain.length.z() == Approx(0.097 + 0.075).epsilon(1e-12));
  // Walls on every side; the top one above the headroom, closed (the mesh's top patches open
  // into the headroom, not through it).
  REQUIRE(s.walls.size() == 6);
  for (const PlaneWall& wall : s.walls)
    if (wall.axis == 2 && wall.high_side) {
      CHECK(wall.position == Approx(0.172).epsilon(1e-12));
      CHECK(wall.openings.empty());
    }
  // The sand, then the structure's spheres: the sand's contact law at the structure's density,
  // 0.325 kg over its 5,473 spheres of 2 mm.
  REQUIRE(s.materials.size() == 2);
  CHECK(structure_material(scene, 0) == 1);
  CHECK(s.materials[1].normal_stiffness == 1e5);
  CHECK(s.materials[1].friction == 0.5);
  CHECK(s.materials[1].density == Approx(0.325 / (5473 * 4.0 / 3.0 * M_PI * 1e-9)).epsilon(1e-12));
  // At 100 g (the centrifuge's g_level times domain.gravity).
  CHECK(s.gravity.z() == Approx(-981.0));
}
