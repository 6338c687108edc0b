// The engine's machinery: the stable time step and its refusal, the neighbour list against a
// brute-force search, the tangential history across rebuilds and reorderings, walls with an
// opening and spheres taken out, the size sampler.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <sstream>

#include "quicksand/dem/engine.hpp"
#include "quicksand/dem/neighbour_list.hpp"
#include "quicksand/dem/size_sampler.hpp"
#include "sand.hpp"

using namespace quicksand::dem;
using namespace dem_test;

namespace {

Particles two_resting_spheres(double r_small) {
  Particles p;
  p.add_sphere(Vector3(0, 0, 0), r_small, density, 0);
  p.add_sphere(Vector3(5e-3, 0, 0), radius, density, 0);
  return p;
}

std::string text(double value) {
  std::ostringstream out;
  out.precision(4);
  out << value;
  return out.str();
}

}  // namespace

TEST_CASE("the time step: the largest stable step from the contact time, a larger one refused", "[dem][time-step]") {
  SECTION("Hertz-Mindlin: 0.2 of the smallest sphere's Rayleigh time") {
    DemSettings settings = open_box(ContactLaw::hertz_mindlin, sand(0.6));
    // r = 0.3 mm: T_R = 2.98845e-5 s by hand (tests/closures/test_contact.cpp), below Hertz's
    // contact time at 1 m/s for the pair (~7e-5 s).
    const DemEngine engine(settings, two_resting_spheres(3e-4));
    CHECK(engine.largest_stable_time_step() == Approx(0.2 * 2.98845e-5).epsilon(1e-5));
    CHECK(engine.time_step() == engine.largest_stable_time_step());
    settings.time_step = 2e-6;  // LIGGGHTS's benchmark step: accepted
    CHECK(DemEngine(settings, two_resting_spheres(3e-4)).time_step() == 2e-6);
    settings.time_step = 1e-5;
    CHECK_THROWS_WITH(DemEngine(settings, two_resting_spheres(3e-4)),
                      Catch::Contains("1e-05 s is above the largest stable step " + text(0.2 * 2.98845e-5) + " s"));
  }
  SECTION("linear spring-dashpot: 0.2 of the spring's contact time") {
    DemSettings settings = open_box(ContactLaw::linear_spring_dashpot, sand(1.0));
    // Undamped: t_c = pi sqrt(m*/k_n) with m* of the two smallest spheres (one sphere of r = 0.3 mm
    // against itself is the shortest pair that could occur).
    const double m = density * 4.0 / 3.0 * std::numbers::pi * 2.7e-11;
    const double t_c = std::numbers::pi * std::sqrt(0.5 * m / linear_stiffness);
    settings.time_step_safety = 0.1;
    CHECK(DemEngine(settings, two_resting_spheres(3e-4)).largest_stable_time_step() == Approx(0.1 * t_c).epsilon(1e-12));
    settings.time_step = 2.0 * 0.1 * t_c;
    CHECK_THROWS_WITH(DemEngine(settings, two_resting_spheres(3e-4)), Catch::Contains("largest stable step " + text(0.1 * t_c) + " s"));
  }
  SECTION("a stiff wall shortens the Hertz contact below the Rayleigh time") {
    DemSettings settings = open_box(ContactLaw::hertz_mindlin, sand(0.6));
    settings.wall_material.youngs_modulus = 2e11;
    settings.walls = {PlaneWall{2, false, -1e-3, 0.0, {}}};
    settings.impact_velocity = 50.0;
    // Sphere-wall, r = 0.3 mm at 50 m/s: R* = r, m* = m, 1/E* = 0.91/8e6 + 0.91/2e11.
    const double m = density * 4.0 / 3.0 * std::numbers::pi * 2.7e-11;
    const double E_eff = 1.0 / (0.91 / 8e6 + 0.91 / 2e11);
    const double t_wall = 2.87 * std::pow(m * m / (3e-4 * E_eff * E_eff * 50.0), 0.2);
    REQUIRE(t_wall < 2.98845e-5);
    CHECK(DemEngine(settings, two_resting_spheres(3e-4)).largest_stable_time_step() == Approx(0.2 * t_wall).epsilon(1e-12));
  }
}

TEST_CASE("the neighbour list holds exactly the pairs within the skin, periodic images included", "[dem][neighbours]") {
  Random random(42);
  Domain domain;
  domain.origin = Vector3(-1e-3, 0, 0);
  domain.length = Vector3(8e-3, 9e-3, 10e-3);
  domain.periodic = {true, true, false};
  std::vector<Vector3> positions;
  std::vector<double> radii;
  for (int i = 0; i < 400; ++i) {
    positions.push_back(domain.origin + Vector3(random.uniform() * domain.length[0], random.uniform() * domain.length[1],
                                                random.uniform() * domain.length[2]));
    radii.push_back(random.uniform(0.3e-3, 0.7e-3));
  }
  const double skin = 0.2e-3;
  NeighbourList list(domain, 0.7e-3, skin);
  list.build(positions, radii);
  std::set<std::pair<std::uint32_t, std::uint32_t>> listed;
  for (std::size_t k = 0; k < list.pair_count(); ++k) {
    const std::uint32_t i = list.first()[k], j = list.second()[k];
    REQUIRE(i < j);
    CHECK(listed.insert({i, j}).second);  // each pair once
    // The stored image is the nearest one.
    const Vector3 d = positions[j] + list.image_shift(list.image()[k]) - positions[i];
    CHECK((d - domain.minimum_image(positions[i], positions[j])).norm() < 1e-15);
  }
  std::size_t expected = 0;
  for (std::uint32_t i = 0; i < positions.size(); ++i)
    for (std::uint32_t j = i + 1; j < positions.size(); ++j)
      if (domain.minimum_image(positions[i], positions[j]).norm() < radii[i] + radii[j] + skin) {
        ++expected;
        CHECK(listed.count({i, j}) == 1);
      }
  CHECK(list.pair_count() == expected);
  CHECK(expected > 100);
  // Moving one sphere by just under skin/2 keeps the list; just over asks for a rebuild.
  std::vector<Vector3> moved = positions;
  moved[17].x() += 0.49 * skin;
  CHECK_FALSE(list.needs_rebuild(moved));
  moved[17].x() += 0.02 * skin;
  CHECK(list.needs_rebuild(moved));
}

TEST_CASE("the tangential history survives a neighbour-list rebuild and a reordering", "[dem][history]") {
  // Two spheres pressed together along x and sheared along y (sticking, mu = 0.5): the spring
  // grows every step. Two far spheres stretch the cell grid so that sorting by cell puts the pair
  // in the opposite order (the spring must then change sign with the pair). The run with a
  // rebuild and sort half way must give the same force, to round-off, as the run without.
  const auto make = [] {
    DemSettings settings = open_box(ContactLaw::hertz_mindlin, sand(0.6, 0.5));
    settings.time_step = 1e-7;
    settings.sort_every = 0;  // no sorting but the one asked for
    Particles p;
    p.add_sphere(Vector3(0.49e-3, 0, 0), radius, density, 0, Vector3(-0.02, 0.05, 0));  // id 0, in the higher cell
    p.add_sphere(Vector3(-0.49e-3, 0, 0), radius, density, 0, Vector3(0.02, -0.05, 0.01));
    p.add_sphere(Vector3(-10e-3, 5e-3, 0), radius, density, 0);
    p.add_sphere(Vector3(10e-3, -5e-3, 0), radius, density, 0);
    return DemEngine(settings, p);
  };
  DemEngine plain = make(), rebuilt = make();
  const auto index_of = [](const DemEngine& e, std::int64_t id) {
    for (std::size_t i = 0; i < e.particles().size(); ++i)
      if (e.particles().id[i] == id) return i;
    FAIL("no sphere " << id);
    return std::size_t{0};
  };
  plain.run(100);
  rebuilt.run(100);
  const long builds = rebuilt.statistics().list_builds;
  rebuilt.rebuild_neighbour_list(true);
  CHECK(rebuilt.statistics().list_builds == builds + 1);
  CHECK(index_of(rebuilt, 0) > index_of(rebuilt, 1));  // the pair's order turned round
  plain.run(100);
  rebuilt.run(100);
  REQUIRE(plain.contact_count() == 1);
  const Vector3 force = plain.particles().force[index_of(plain, 0)];
  const Vector3 force_after_rebuild = rebuilt.particles().force[index_of(rebuilt, 0)];
  // The tangential (y, z) part is a real share of the force, so a lost spring would show.
  CHECK(std::hypot(force.y(), force.z()) > 0.05 * force.norm());
  CHECK((force_after_rebuild - force).norm() <= 1e-12 * force.norm());
  CHECK((rebuilt.particles().torque[index_of(rebuilt, 1)] - plain.particles().torque[index_of(plain, 1)]).norm() <=
        1e-12 * plain.particles().torque[index_of(plain, 1)].norm());
}

TEST_CASE("a wall's tangential history follows its sphere through a reordering", "[dem][history][wall]") {
  // A sphere pressed into the floor and dragged along x; two others, in lower cells, spread the
  // grid so that the sort moves it to the end.
  const auto make = [] {
    DemSettings settings = open_box(ContactLaw::linear_spring_dashpot, sand(0.6, 0.5));
    settings.time_step = 1e-8;
    settings.sort_every = 0;
    settings.walls = {PlaneWall{2, false, 0.0, 0.0, {}}};
    Particles p;
    p.add_sphere(Vector3(0, 10e-3, radius - 1e-6), radius, density, 0, Vector3(0.01, 0, 0));
    p.add_sphere(Vector3(-10e-3, -10e-3, 1e-3), radius, density, 0);
    p.add_sphere(Vector3(10e-3, -10e-3, 1e-3), radius, density, 0);
    return DemEngine(settings, p);
  };
  DemEngine plain = make(), rebuilt = make();
  plain.run(50);
  rebuilt.run(50);
  rebuilt.rebuild_neighbour_list(true);
  REQUIRE(rebuilt.particles().id[0] != 0);
  plain.run(50);
  rebuilt.run(50);
  std::size_t moved = 0;
  while (rebuilt.particles().id[moved] != 0) ++moved;
  const Vector3 force = plain.particles().force[0];
  CHECK(std::abs(force.x()) > 1e-3 * std::abs(force.z()));
  CHECK((rebuilt.particles().force[moved] - force).norm() <= 1e-12 * force.norm());
}

TEST_CASE("periodic positions wrap at a rebuild, and a moving wall pushes", "[dem][boundaries]") {
  DemSettings settings = open_box(ContactLaw::hertz_mindlin, sand(0.6));
  settings.domain.origin = Vector3::Zero();
  settings.domain.length = Vector3(5e-3, 5e-3, 5e-3);
  settings.domain.periodic = {true, false, false};
  // The ceiling comes down at 0.1 m/s onto a sphere at rest.
  settings.walls = {PlaneWall{2, true, 2.0e-3, -0.1, {}}};
  settings.time_step = 1e-6;
  Particles p;
  p.add_sphere(Vector3(4.9e-3, 2.5e-3, 1e-3), radius, density, 0, Vector3(1.0, 0, 0));
  DemEngine engine(settings, p);
  engine.run(1000);  // 1 ms: x = 5.9 mm -> 0.9 mm; the wall at 1.9 mm touches the sphere's top (1.5 mm) after 5 ms
  CHECK(engine.particles().position[0].x() == Approx(0.9e-3).margin(1e-9));
  CHECK(engine.walls()[0].position == Approx(1.9e-3).epsilon(1e-12));
  engine.run(6000);
  CHECK(engine.particles().velocity[0].z() < -0.1);  // knocked down faster than the wall moves
  CHECK_THROWS_AS(DemEngine([&] {
                    DemSettings bad = settings;
                    bad.walls = {PlaneWall{0, false, 0.0, 0.0, {}}};
                    return bad;
                  }(),
                            p),
                  std::invalid_argument);
}

namespace {

// A floor at z = 0 with a slot 2 mm wide around x = 6 mm, in an 8 x 4 mm box open below.
DemSettings slotted_floor() {
  DemSettings settings = open_box(ContactLaw::hertz_mindlin, sand(0.6, 0.5));
  settings.domain.origin = Vector3(0, 0, -5e-3);
  settings.domain.length = Vector3(8e-3, 4e-3, 10e-3);
  settings.gravity = Vector3(0, 0, -9.81);
  PlaneWall floor{2, false, 0.0, 0.0, {}};
  floor.openings.push_back({{5e-3, 7e-3}, {0.0, 4e-3}});
  settings.walls = {floor};
  settings.time_step = 2e-6;
  return settings;
}

}  // namespace

TEST_CASE("a sphere over a wall's opening falls through it, and the spheres beside it stay on the wall", "[dem][boundaries]") {
  Particles p;
  p.add_sphere(Vector3(1.5e-3, 2e-3, radius), radius, density, 0);  // on the floor
  p.add_sphere(Vector3(2.5e-3, 2e-3, radius), radius, density, 0, Vector3(0.01, 0, 0));
  p.add_sphere(Vector3(6e-3, 2e-3, 1e-3), radius, density, 0);       // over the slot
  DemEngine engine(slotted_floor(), p);
  // Free fall from z = 1 mm to z = -3 mm: sqrt(2 * 4 mm / g) = 28.6 ms.
  engine.run(15000);
  const auto index_of = [&](std::int64_t id) {
    for (std::size_t i = 0; i < engine.particles().size(); ++i)
      if (engine.particles().id[i] == id) return i;
    return engine.particles().size();
  };
  const Particles& q = engine.particles();
  CHECK(q.position[index_of(2)].z() == Approx(1e-3 - 0.5 * 9.81 * 0.03 * 0.03).epsilon(1e-6));  // fell freely through
  CHECK(q.position[index_of(0)].z() == Approx(radius).epsilon(1e-3));                          // held by the floor
  CHECK(q.position[index_of(1)].z() == Approx(radius).epsilon(1e-3));
}

TEST_CASE("taking a sphere out keeps the other spheres' contact springs", "[dem][boundaries]") {
  // Two spheres on the floor pressed 1 um into each other, sliding past each other along y, and a
  // third over the slot: after a few steps their contact and both floor contacts hold springs.
  Particles p;
  p.add_sphere(Vector3(1.5e-3, 2e-3, radius), radius, density, 0, Vector3(0, 0.01, 0));
  p.add_sphere(Vector3(2.499e-3, 2e-3, radius), radius, density, 0, Vector3(0, -0.01, 0));
  p.add_sphere(Vector3(6e-3, 2e-3, 1e-3), radius, density, 0);
  DemEngine engine(slotted_floor(), p);
  engine.run(20);
  const ContactHistory before = engine.contact_history();
  REQUIRE(before.pairs.size() == 1);
  REQUIRE(before.walls.size() == 2);
  std::vector<bool> out(engine.particles().size(), false);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = engine.particles().id[i] == 2;
  CHECK(engine.remove_spheres(out) == 1);
  REQUIRE(engine.particles().size() == 2);
  const ContactHistory after = engine.contact_history();
  REQUIRE(after.pairs.size() == 1);
  CHECK(after.pairs[0].first == before.pairs[0].first);
  CHECK(after.pairs[0].spring == before.pairs[0].spring);
  REQUIRE(after.walls.size() == 2);
  for (std::size_t w = 0; w < 2; ++w) CHECK(after.walls[w].spring == before.walls[w].spring);
  engine.run(100);  // and it goes on
  CHECK(engine.particles().position[0].z() == Approx(radius).epsilon(1e-3));
}

TEST_CASE("the size sampler reproduces the sieve curve's mass fractions", "[dem][sizes]") {
  // Two classes: 30% of the mass in 0.5-1 mm, 70% in 1-2 mm.
  const SizeSampler sampler(quicksand::scene::SizeDistribution{{0.5e-3, 1e-3, 2e-3}, {0.3, 0.7}});
  // Number fractions by hand: mean d^3 = (b^4 - a^4)/(4 (b - a)): 0.46875e-9 and 3.75e-9 m3;
  // 0.3/0.46875 : 0.7/3.75 = 0.64 : 0.18667 -> 0.77419 : 0.22581.
  CHECK(sampler.number_fractions()[0] == Approx(0.77419).epsilon(1e-4));
  Random random(1);
  double mass_small = 0.0, mass_all = 0.0;
  double smallest = 1.0, largest = 0.0;
  for (int n = 0; n < 200000; ++n) {
    const double d = sampler.draw_diameter(random);
    smallest = std::min(smallest, d);
    largest = std::max(largest, d);
    (d < 1e-3 ? mass_small : mass_all) += d * d * d;
  }
  mass_all += mass_small;
  // 200,000 draws: the mass fraction's sampling error is ~1e-3.
  CHECK(mass_small / mass_all == Approx(0.3).margin(0.005));
  CHECK(smallest >= 0.5e-3);
  CHECK(largest <= 2e-3);
  // A seed gives the same diameters.
  Random a(9), b(9);
  for (int n = 0; n < 10; ++n) CHECK(sampler.draw_diameter(a) == sampler.draw_diameter(b));
  CHECK_THROWS_AS(SizeSampler(quicksand::scene::SizeDistribution{{1e-3, 0.5e-3}, {1.0}}), std::invalid_argument);
  CHECK_THROWS_AS(SizeSampler(quicksand::scene::SizeDistribution{{0.5e-3, 1e-3, 2e-3}, {0.3, 0.6}}), std::invalid_argument);
}
