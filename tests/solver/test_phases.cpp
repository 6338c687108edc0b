// The two-fluid model's phase table: each phase's properties found by its index or its name,
// against the scene that defined them.
#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>

#include "quicksand/scene/scene.hpp"
#include "quicksand/tfm/phases.hpp"

using namespace quicksand;

namespace {

// Two solids listed coarse first, so that the phase order is the scene's, not the sizes'.
const char* const two_sands = R"(
[domain]
dimension = 2
length = [0.01, 0.01]
[mesh]
cells = [2, 2]
[fluid]
density = 998.0
viscosity = 1.0e-3
[[solids]]
name = "coarse"
diameter = 2.0e-3
density = 2650.0
restitution = 0.8
friction_angle = 35.0
max_packing = 0.62
[[solids]]
name = "fine"
diameter = 0.5e-3
density = 2700.0
restitution = 0.9
friction_angle = 30.0
max_packing = 0.6
[closures]
drag = "syamlal-obrien"
packing = "yu-standish"
[[initial.regions]]
min = [0.0, 0.0]
max = [0.01, 0.005]
eps_s = [0.3, 0.2]
[time]
end = 0.01
dt = 1.0e-4
)";

}  // namespace

TEST_CASE("phase table: the fluid apart, the solids by phase index and by name, as the scene gives them", "[phases]") {
  const scene::Scene s = scene::parse_scene(two_sands, "two_sands.toml");
  const tfm::PhaseTable phases(s);
  CHECK(phases.count() == 3);
  CHECK(phases.solid_count() == 2);
  CHECK(phases.fluid().density == 998.0);
  CHECK(phases.fluid().viscosity == 1.0e-3);
  CHECK(phases.find_solid("coarse") == 1);
  CHECK(phases.find_solid("fine") == 2);
  CHECK(phases.solid(2).name == "fine");
  CHECK(phases.solid(2).diameter == 0.5e-3);
  CHECK(phases.solid(2).restitution == 0.9);
  CHECK(phases.solid(1).max_packing == 0.62);
  // Friction angles in radians, as the scene holds them; the mixture's is the first solid's.
  CHECK(phases.mixture_friction_angle() == Approx(35.0 * 3.14159265358979 / 180.0).epsilon(1e-12));
  CHECK(phases.densities() == std::vector<double>{998.0, 2650.0, 2700.0});
  CHECK(phases.density(2) == 2700.0);
  REQUIRE(phases.solid_diameters().size() == 2);
  CHECK(phases.solid_diameters()[tfm::PhaseTable::solid_entry(2)] == 0.5e-3);
  CHECK(phases.solid_max_packings()[tfm::PhaseTable::solid_entry(1)] == 0.62);
  CHECK(phases.describe(0) == "the fluid");
  CHECK(phases.describe(1) == "solid \"coarse\"");
}

TEST_CASE("phase table: an index that is no solid, or a name no solid has, is refused with what there is", "[phases]") {
  const tfm::PhaseTable phases(scene::parse_scene(two_sands, "two_sands.toml"));
  CHECK_THROWS_AS(phases.solid(0), std::out_of_range);  // the fluid
  CHECK_THROWS_AS(phases.solid(3), std::out_of_range);
  CHECK_THROWS_WITH(phases.find_solid("gravel"), "no solid phase is called \"gravel\" (the solids: \"coarse\", \"fine\")");
}
