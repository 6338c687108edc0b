// Preparing a packing: insertion without overlap at the solids fraction asked, settling under
// gravity onto a floor, and the packing file's exact round trip.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "quicksand/dem/packing.hpp"
#include "sand.hpp"

using namespace quicksand::dem;
using namespace dem_test;

namespace {

const SizeSampler sand_sizes(quicksand::scene::SizeDistribution{{0.6e-3, 1.4e-3}, {1.0}});

Domain periodic_column() {
  Domain d;
  d.origin = Vector3::Zero();
  d.length = Vector3(6e-3, 6e-3, 20e-3);
  d.periodic = {true, true, false};
  return d;
}

double solids_volume(const Particles& p) {
  double v = 0.0;
  for (double r : p.radius) v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return v;
}

// The part of the spheres' volume between the planes z = low and z = high: for each sphere the
// integral of pi (r^2 - (z - z0)^2) dz over its chords in the slab.
double solids_volume_between(const Particles& p, double low, double high) {
  double v = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i], z0 = p.position[i].z();
    const double a = std::max(low, z0 - r), b = std::min(high, z0 + r);
    if (b <= a) continue;
    const auto primitive = [&](double z) { return r * r * z - std::pow(z - z0, 3) / 3.0; };
    v += std::numbers::pi * (primitive(b) - primitive(a));
  }
  return v;
}

}  // namespace

TEST_CASE("random insertion: no overlap, the solids fraction asked, reproducible", "[dem][packing]") {
  const Domain domain = periodic_column();
  const InsertionRegion region{Vector3(0, 0, 0), Vector3(6e-3, 6e-3, 10e-3)};
  const Particles p = insert_random(domain, region, sand_sizes, density, 0, 0.3, 5);
  // The last sphere crosses the target: the fraction is 0.3 plus at most one sphere's share.
  const double region_volume = 6e-3 * 6e-3 * 10e-3;
  CHECK(solids_volume(p) / region_volume >= 0.3);
  CHECK(solids_volume(p) / region_volume < 0.3 + 4.0 / 3.0 * std::numbers::pi * std::pow(0.7e-3, 3) / region_volume);
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(p.position[i].z() - p.radius[i] >= 0.0);
    CHECK(p.position[i].z() + p.radius[i] <= 10e-3);
    for (std::size_t j = i + 1; j < p.size(); ++j)
      REQUIRE(domain.minimum_image(p.position[i], p.position[j]).norm() >= p.radius[i] + p.radius[j]);
  }
  const Particles again = insert_random(domain, region, sand_sizes, density, 0, 0.3, 5);
  CHECK(again.position == p.position);
  CHECK_THROWS_WITH(insert_random(domain, region, sand_sizes, density, 0, 0.6, 5, 200), Catch::Contains("found no free place"));
}

TEST_CASE("settling onto a floor under gravity comes to rest, the floor carries the weight, and the packing file reads back exactly",
          "[dem][packing]") {
  const Domain domain = periodic_column();
  const Particles inserted =
      insert_random(domain, InsertionRegion{Vector3(0, 0, 0), Vector3(6e-3, 6e-3, 16e-3)}, sand_sizes, density, 0, 0.3, 2);
  DemSettings settings;
  settings.contact_law = ContactLaw::hertz_mindlin;
  settings.materials = {sand(0.6, 0.5, 0.1)};
  settings.wall_material = settings.materials[0];
  settings.rolling_resistance = true;
  settings.domain = domain;
  settings.walls = {PlaneWall{2, false, 0.0, 0.0, {}}};
  settings.gravity = Vector3(0, 0, -9.81);
  settings.time_step = 5e-6;
  DemEngine engine(settings, inserted);
  // At rest: less kinetic energy than a thousandth of one mean sphere's m g d.
  const double mean_mass = density * solids_volume(inserted) / static_cast<double>(inserted.size());
  REQUIRE(settle(engine, 1e-3 * mean_mass * 9.81 * 1e-3, 0.5));
  const Particles& settled = engine.particles();
  // The solids fraction inside the bed, 2 mm (two mean diameters) clear of the floor's layering
  // and of the rough top, lies in the random loose to random close range of spheres,
  // 0.55-0.64 (Onoda & Liniger 1990, Phys. Rev. Lett. 64, 2727; Scott & Kilgour 1969); a
  // polydisperse bed may pack a little closer.
  double top = 0.0;
  for (std::size_t i = 0; i < settled.size(); ++i) top = std::max(top, settled.position[i].z() + settled.radius[i]);
  REQUIRE(top > 6e-3);
  const double fraction = solids_volume_between(settled, 2e-3, top - 2e-3) / (6e-3 * 6e-3 * (top - 4e-3));
  CAPTURE(fraction, top, engine.time(), engine.coordination_number());
  CHECK(fraction > 0.55);
  CHECK(fraction < 0.66);
  CHECK(engine.coordination_number() > 3.5);

  // Measured contact forces. Sphere i's balance is F_i = m_i g + sum_c f_c, F_i = m_i a_i the total
  // force of the step, so over the bed (the internal contacts cancelling pair by pair) the
  // spheres push the floor with M g - sum_i F_i. Taking the same balances against the positions,
  // the internal contacts' moments pair up into branch vectors and
  //   sum_i W_i,zz = sum_floor contacts z_c f_c,z - sum_i z_i (F_i,z - m_i g_z)
  // (the periodic x and y do not enter zz). The floor's contact points lie halfway through their
  // overlaps, z_c = -delta_i/2 with delta_i = r_i - z_i, so the first sum is at most
  // max(delta)/2 |F_floor|. Both hold whatever is left of the settling's motion; the bed at rest
  // makes sum F_i small against the weight.
  engine.measure_next_forces();
  engine.step();
  REQUIRE(engine.measured());
  CHECK(engine.measured_time() == Approx(engine.time()).epsilon(1e-12));
  double weight = 0.0, net_force_z = 0.0, expected_zz = 0.0, stress_zz = 0.0, floor_overlap = 0.0;
  for (std::size_t i = 0; i < settled.size(); ++i) {
    const double m = settled.mass[i], z = settled.position[i].z(), f_z = settled.force[i].z();
    weight += m * 9.81;
    net_force_z += f_z;
    expected_zz -= z * (f_z + m * 9.81);
    stress_zz += engine.stress_moments()[i](2, 2);
    floor_overlap = std::max(floor_overlap, settled.radius[i] - z);
  }
  REQUIRE(engine.wall_forces().size() == 1);
  CAPTURE(engine.wall_forces()[0].transpose(), weight, net_force_z, stress_zz, expected_zz);
  CHECK(engine.wall_forces()[0].z() == Approx(-weight - net_force_z).epsilon(1e-9));
  CAPTURE(floor_overlap);
  REQUIRE(floor_overlap > 0.0);
  CHECK(std::abs(stress_zz - expected_zz) <= 0.5 * floor_overlap * std::abs(engine.wall_forces()[0].z()) * (1.0 + 1e-9));
  CHECK(std::abs(net_force_z) < 0.01 * weight);
  CHECK(stress_zz < 0.0);  // compressed
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "quicksand_test_packing.txt";
  const ContactHistory history = engine.contact_history();
  REQUIRE(history.pairs.size() > settled.size());  // a settled bed's contacts hold tangential springs
  REQUIRE(!history.walls.empty());
  save_packing(file, settled, history);
  const Particles loaded = load_packing(file);
  CHECK(loaded.position == settled.position);
  CHECK(loaded.velocity == settled.velocity);
  CHECK(loaded.angular_velocity == settled.angular_velocity);
  CHECK(loaded.radius == settled.radius);
  CHECK(loaded.mass == settled.mass);
  CHECK(loaded.inertia == settled.inertia);
  CHECK(loaded.id == settled.id);
  CHECK(loaded.material == settled.material);
  // The springs come back by sphere id, into an engine that sorts the spheres its own way: each
  // pair's spring again, negated where the pair is listed the other way round.
  const auto canonical = [](ContactHistory h) {
    for (auto& c : h.pairs)
      if (c.first > c.second) std::swap(c.first, c.second), c.spring = -c.spring;
    std::sort(h.pairs.begin(), h.pairs.end(), [](const auto& a, const auto& b) { return std::pair(a.first, a.second) < std::pair(b.first, b.second); });
    std::sort(h.walls.begin(), h.walls.end(), [](const auto& a, const auto& b) { return std::pair(a.sphere, a.wall) < std::pair(b.sphere, b.wall); });
    return h;
  };
  const ContactHistory read_back = canonical(load_contact_history(file));
  DemEngine restarted(settings, loaded);
  restarted.restore_contact_history(load_contact_history(file));
  const ContactHistory restored = canonical(restarted.contact_history());
  const ContactHistory saved = canonical(history);
  REQUIRE(read_back.pairs.size() == saved.pairs.size());
  REQUIRE(restored.pairs.size() == saved.pairs.size());
  REQUIRE(restored.walls.size() == saved.walls.size());
  // The file keeps them bit for bit. A restart's first force evaluation turns each spring into
  // its contact's tangent plane and holds it to Coulomb's limit at the state it starts from (the
  // step's end, not its middle, where the damping of a sliding contact was taken): the same as
  // the settled engine restored from its own history gives, to round-off (the restart wraps
  // the periodic positions into the box, which changes their last bits).
  engine.restore_contact_history(history);
  const ContactHistory reference = canonical(engine.contact_history());
  REQUIRE(reference.pairs.size() == saved.pairs.size());
  bool same_ids = true, same_file = true, same_springs = true;
  for (std::size_t k = 0; k < saved.pairs.size(); ++k) {
    same_ids = same_ids && read_back.pairs[k].first == saved.pairs[k].first && restored.pairs[k].first == saved.pairs[k].first &&
               restored.pairs[k].second == saved.pairs[k].second;
    same_file = same_file && read_back.pairs[k].spring == saved.pairs[k].spring;
    same_springs = same_springs && (restored.pairs[k].spring - reference.pairs[k].spring).norm() <= 1e-9 * reference.pairs[k].spring.norm();
  }
  for (std::size_t k = 0; k < saved.walls.size(); ++k) {
    same_ids = same_ids && restored.walls[k].sphere == saved.walls[k].sphere;
    same_springs = same_springs && (restored.walls[k].spring - reference.walls[k].spring).norm() <= 1e-9 * reference.walls[k].spring.norm();
  }
  CHECK(same_ids);
  CHECK(same_file);
  CHECK(same_springs);
  {
    std::ofstream broken(file);
    broken << "# quicksand DEM packing 1\n# columns\n2\n0 0 1e-3 1e-6\n";
  }
  CHECK_THROWS_WITH(load_packing(file), Catch::Contains(":4: expected 12 numbers"));
  // Version 3 keeps clumps by their members' ids: one naming a sphere the file lacks, or a
  // sphere twice, is refused with its line.
  const std::string spheres =
      "# quicksand DEM packing 3\n# made from: \n# columns\n2\n"
      "7 0 1e-3 1e-6 1e-12 0 0 0 0 0 0 0 0 0\n9 0 1e-3 1e-6 1e-12 2e-3 0 0 0 0 0 0 0 0\n"
      "# contacts\n0\n# wall contacts\n0\n# clumps\n1\n";
  {
    std::ofstream unknown(file);
    unknown << spheres << "2 7 8\n";
  }
  CHECK_THROWS_WITH(read_packing_file(file), Catch::Contains(":13: a clump names sphere id 8, which the file does not hold"));
  {
    std::ofstream twice(file);
    twice << "# quicksand DEM packing 3\n# made from: \n# columns\n2\n"
             "7 0 1e-3 1e-6 1e-12 0 0 0 0 0 0 0 0 0\n9 0 1e-3 1e-6 1e-12 2e-3 0 0 0 0 0 0 0 0\n"
             "# contacts\n0\n# wall contacts\n0\n# clumps\n2\n2 7 9\n1 9\n";
  }
  CHECK_THROWS_WITH(read_packing_file(file), Catch::Contains(":14: sphere id 9 is a member of two clumps"));
  {
    std::ofstream good(file);
    good << spheres << "2 9 7\n";
  }
  const PackingFile read = read_packing_file(file);
  REQUIRE(read.clumps.size() == 1);
  CHECK(read.clumps[0].members == std::vector<std::size_t>{1, 0});
  std::filesystem::remove(file);
}
