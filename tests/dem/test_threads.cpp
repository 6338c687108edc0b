// Two threads give the motion of one: the same contacts, forces summed in another order.
#include <catch2/catch.hpp>

#include <algorithm>

#include "quicksand/dem/packing.hpp"
#include "sand.hpp"

using namespace quicksand::dem;
using namespace dem_test;

TEST_CASE("the contact loop on two threads moves the spheres as on one, to round-off", "[dem][threads]") {
  DemSettings settings;
  settings.contact_law = ContactLaw::hertz_mindlin;
  settings.materials = {sand(0.6, 0.5, 0.1)};
  settings.wall_material = settings.materials[0];
  settings.rolling_resistance = true;
  settings.domain.origin = Vector3::Zero();
  settings.domain.length = Vector3(6e-3, 6e-3, 20e-3);
  settings.domain.periodic = {true, true, false};
  settings.walls = {PlaneWall{2, false, 0.0, 0.0, {}}};
  settings.gravity = Vector3(0, 0, -9.81);
  settings.time_step = 5e-6;
  const SizeSampler sizes(quicksand::scene::SizeDistribution{{0.6e-3, 1.4e-3}, {1.0}});
  // A bed falling onto the floor: 30 ms in, the lower spheres are piling up, the upper still falling.
  DemEngine falling(settings, insert_random(settings.domain, InsertionRegion{Vector3::Zero(), Vector3(6e-3, 6e-3, 8e-3)}, sizes,
                                            density, 0, 0.3, 4));
  falling.run(6000);
  REQUIRE(falling.contact_count() > 50);

  const auto run = [&](int threads) {
    DemSettings s = settings;
    s.threads = threads;
    DemEngine engine(s, falling.particles());
    engine.run(300);
    return engine.particles();
  };
  const Particles one = run(1), two = run(2), two_again = run(2);
  double speed = 0.0, position_difference = 0.0, velocity_difference = 0.0;
  for (std::size_t i = 0; i < one.size(); ++i) {
    REQUIRE(one.id[i] == two.id[i]);
    speed = std::max(speed, one.velocity[i].norm());
    position_difference = std::max(position_difference, (one.position[i] - two.position[i]).norm());
    velocity_difference = std::max(velocity_difference, (one.velocity[i] - two.velocity[i]).norm());
  }
  CAPTURE(position_difference, velocity_difference, speed);
  // Round-off (1e-16 relative) grown over 300 steps of contacts: far below a micron, a micron per second.
  CHECK(position_difference < 1e-12);
  CHECK(velocity_difference < 1e-9 * std::max(speed, 1e-3));
  // A fixed split of the rows between the threads: the same run twice gives the same numbers.
  CHECK(two.position == two_again.position);
  CHECK(two.velocity == two_again.velocity);
}
