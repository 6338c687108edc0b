// A CFD-DEM scene file read into the DEM engine's settings: the same sand as the two-fluid model.
#include <catch2/catch.hpp>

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
