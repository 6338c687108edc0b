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
  // Walls at the bottom and the top of the 24 mm column only.
  REQUIRE(s.walls.size() == 2);
  CHECK((s.walls[0].axis == 2 && !s.walls[0].high_side && s.walls[0].position == 0.0));
  CHECK((s.walls[1].axis == 2 && s.walls[1].high_side && s.walls[1].position == Approx(0.024)));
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
