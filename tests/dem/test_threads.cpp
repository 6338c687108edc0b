// Two threads give the motion of one: the same contacts, forces summed in another order.
#include <catch2/catch.hpp>

#include <algorithm>
#include <vector>

#include "quicksand/dem/packing.hpp"
#include "sand.hpp"

using namespace quicksand::dem;
using namespace dem_test;

namespace {

// Hertz-Mindlin spheres of `materials` (rolling resistance on) falling onto the floor of a box
// 6 x 6 mm periodic across, at 5 us steps; the walls of the first material.
DemSettings falling_bed(std::vector<Material> materials) {
  DemSettings settings;
  settings.contact_law = ContactLaw::hertz_mindlin;
  settings.materials = std::move(materials);
  settings.wall_material = settings.materials[0];
  settings.rolling_resistance = true;
  settings.domain.origin = Vector3::Zero();
  settings.domain.length = Vector3(6e-3, 6e-3, 20e-3);
  settings.domain.periodic = {true, true, false};
  settings.walls = {PlaneWall{2, false, 0.0, 0.0, {}}};
  settings.gravity = Vector3(0, 0, -9.81);
  settings.time_step = 5e-6;
  return settings;
}

}  // namespace

TEST_CASE("the contact loop on two threads moves the spheres as on one, to round-off", "[dem][threads]") {
  DemSettings settings = falling_bed({sand(0.6, 0.5, 0.1)});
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
  REQUIRE(one.id == two.id);
  const Difference d = difference(one, two);
  CAPTURE(d.position, d.velocity, d.speed);
  // Round-off (1e-16 relative) grown over 300 steps of contacts: far below a micron, a micron per second.
  CHECK(d.position < 1e-12);
  CHECK(d.velocity < 1e-9 * std::max(d.speed, 1e-3));
  // A fixed split of the rows between the threads: the same run twice gives the same numbers.
  CHECK(two.position == two_again.position);
  CHECK(two.velocity == two_again.velocity);
}

TEST_CASE("spheres of two densities and one contact law move as the per-pair law's loop moves them", "[dem][materials]") {
  // Two materials alike but for density take the contact loop of one law (two contacts at a time,
  // the law held once); a second material whose friction differs in the 13th digit takes the loop
  // that looks up each pair's law. The dashpots' m* must come out the same in both.
  Material heavy = sand(0.6, 0.5, 0.1);
  heavy.density = 3.0 * density;
  DemSettings settings = falling_bed({sand(0.6, 0.5, 0.1), heavy});
  const SizeSampler sizes(quicksand::scene::SizeDistribution{{0.6e-3, 1.4e-3}, {1.0}});
  Particles spheres = insert_random(settings.domain, InsertionRegion{Vector3::Zero(), Vector3(6e-3, 6e-3, 8e-3)}, sizes, density, 0, 0.3, 4);
  for (std::size_t i = 1; i < spheres.size(); i += 2) {
    spheres.material[i] = 1;
    spheres.mass[i] *= 3.0;
    spheres.inertia[i] *= 3.0;
  }
  DemEngine falling(settings, spheres);
  falling.run(6000);
  REQUIRE(falling.contact_count() > 50);

  const auto run = [&](double friction_of_heavy) {
    DemSettings s = settings;
    s.materials[1].friction = friction_of_heavy;
    DemEngine engine(s, falling.particles());
    engine.run(300);
    return engine.particles();
  };
  const Particles one_law = run(0.5), per_pair = run(0.5 * (1.0 + 1e-13));
  REQUIRE(one_law.id == per_pair.id);
  const Difference d = difference(one_law, per_pair);
  CAPTURE(d.position, d.velocity, d.speed);
  // Round-off and the friction's 1e-13 grown over 300 steps: as between one thread and two.
  CHECK(d.position < 1e-12);
  CHECK(d.velocity < 1e-9 * std::max(d.speed, 1e-3));
}

TEST_CASE("a run of steps moves the spheres as its steps one by one, bit for bit", "[dem][integration]") {
  // run() shares a pass between one step's closing half kick and the next one's opening half kick
  // and drift; the sums are the same, in the same order. With clumps too: every fifth pair of
  // spheres held as a rigid pair where they were inserted, its members placed by the body.
  DemSettings settings = falling_bed({sand(0.6, 0.5, 0.1)});
  const SizeSampler sizes(quicksand::scene::SizeDistribution{{0.8e-3, 1.2e-3}, {1.0}});
  const Particles spheres = insert_random(settings.domain, InsertionRegion{Vector3::Zero(), Vector3(6e-3, 6e-3, 8e-3)}, sizes, density, 0, 0.3, 5);
  for (const bool with_clumps : {false, true}) {
    CAPTURE(with_clumps);
    const Particles& bodies = spheres;
    std::vector<Clump> clumps;
    if (with_clumps)
      for (std::size_t i = 0; i + 1 < bodies.size(); i += 10) clumps.push_back(Clump{{i, i + 1}, {}});
    DemEngine whole(settings, bodies, clumps), one_by_one(settings, bodies, clumps);
    whole.run(6000);
    for (int s = 0; s < 6000; ++s) one_by_one.step();
    REQUIRE(whole.contact_count() > 20);
    CHECK(whole.time() == one_by_one.time());
    CHECK(whole.particles().position == one_by_one.particles().position);
    CHECK(whole.particles().velocity == one_by_one.particles().velocity);
    CHECK(whole.particles().angular_velocity == one_by_one.particles().angular_velocity);
  }
}
