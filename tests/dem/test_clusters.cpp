// Clusters of seven discs standing for one large grain (dem.clusters_from, seed 004's cluster
// elements), and the lid that compacts a settled bed to its regions' eps_s (dem.packing.compaction).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

#include "quicksand/dem/clusters.hpp"
#include "quicksand/dem/from_scene.hpp"
#include "quicksand/dem/packing.hpp"
#include "quicksand/errors.hpp"
#include "quicksand/scene/scene.hpp"
#include "sand.hpp"

using namespace quicksand;
using namespace quicksand::dem;
using namespace dem_test;

TEST_CASE("a cluster's seven discs touch their neighbours, reach the grain's rim and weigh 7/9 of its disc", "[dem][clusters]") {
  const GrainShape disc = GrainShape::disc(1e-3);
  const double d = 2e-3;
  const Vector3 centre(1e-3, 0.5e-3, 3e-3);
  const auto x = cluster_member_centres(centre, d, 0.3);
  // Members of diameter d/3: the centre one touches each of the six (d/3 apart), and each of the
  // six its two neighbours (a regular hexagon's side is its radius); the farthest point is d/2 out.
  for (std::size_t k = 1; k < 7; ++k) {
    CHECK((x[k] - x[0]).norm() == Approx(d / 3.0).epsilon(1e-14));
    CHECK((x[k] - x[k == 6 ? 1 : k + 1]).norm() == Approx(d / 3.0).epsilon(1e-12));
    CHECK(x[k].y() == centre.y());
    CHECK((x[k] - centre).norm() + d / 6.0 == Approx(d / 2.0).epsilon(1e-14));
  }
  CHECK(std::atan2(x[1].z() - centre.z(), x[1].x() - centre.x()) == Approx(0.3).epsilon(1e-14));

  // A bed of one whole disc and two grains to cluster: the whole one first, then 7 members each.
  Particles grains;
  grains.add_grain(disc, Vector3(0, 0.5e-3, 0), 0.4e-3, 2650.0, 0);
  grains.add_grain(disc, Vector3(3e-3, 0.5e-3, 0), 1e-3, 2650.0, 0);
  grains.add_grain(disc, Vector3(6e-3, 0.5e-3, 0), 0.9e-3, 2650.0, 0);
  const Clustered clustered = make_clusters(grains, disc, 1.8e-3, 7);
  REQUIRE(clustered.particles.size() == 15);
  REQUIRE(clustered.clumps.size() == 2);
  CHECK(clustered.particles.radius[0] == 0.4e-3);
  for (std::size_t c = 0; c < 2; ++c) {
    const std::vector<std::size_t>& members = clustered.clumps[c].members;
    REQUIRE(members.size() == 7);
    double mass = 0.0;
    for (std::size_t i : members) mass += clustered.particles.mass[i];
    CHECK(mass == Approx(7.0 / 9.0 * grains.mass[c + 1]).epsilon(1e-13));
    CHECK(clustered.particles.position[members[0]] == grains.position[c + 1]);
    CHECK(clustered.particles.radius[members[3]] == Approx(grains.radius[c + 1] / 3.0).epsilon(1e-15));
  }
  Particles spheres;
  spheres.add_sphere(Vector3::Zero(), 1e-3, 2650.0, 0);
  CHECK_THROWS_WITH(make_clusters(spheres, GrainShape{}, 1e-3, 1), Catch::Contains("clusters are of discs"));
}

TEST_CASE("a sieve class of clusters counts 9/7 as many grains per unit mass as one of whole discs", "[dem][clusters]") {
  const GrainShape disc = GrainShape::disc(1e-3);
  // Half the mass in whole discs of 0.5 mm, half in clusters of 1 mm: per unit mass
  // 0.5 / 0.25 and 0.5 / (7/9 x 1) grains (d in mm), so the clusters are (9/14) / (2 + 9/14) of them.
  const scene::SizeDistribution two{{0.5e-3, 0.5e-3, 1e-3, 1e-3}, {0.5, 0.0, 0.5}};
  const SizeSampler sizes(two, disc, 1e-3);
  const double clusters = (9.0 / 14.0) / (2.0 + 9.0 / 14.0);
  CHECK(sizes.cluster_number_fraction() == Approx(clusters).epsilon(1e-12));
  CHECK(sizes.number_fractions()[0] == Approx(1.0 - clusters).epsilon(1e-12));
  CHECK(sizes.mean_volume() == Approx(std::numbers::pi * 1e-3 / 4.0 * ((1.0 - clusters) * 0.25e-6 + clusters * 7.0 / 9.0 * 1e-6)).epsilon(1e-12));
  CHECK(sizes.solid_volume(1e-3) == Approx(7.0 / 9.0 * disc.volume(0.5e-3)).epsilon(1e-14));
  CHECK(sizes.solid_volume(0.5e-3) == disc.volume(0.25e-3));
  // The particles are the whole discs and the members, a third of 1 mm.
  CHECK(sizes.smallest_particle_diameter() == Approx(1e-3 / 3.0).epsilon(1e-15));
  CHECK(sizes.largest_particle_diameter() == 0.5e-3);
  // A class cannot be half clusters.
  CHECK_THROWS_WITH(SizeSampler(scene::SizeDistribution{{0.5e-3, 1e-3}, {1.0}}, disc, 0.8e-3), Catch::Contains("falls inside the class"));
}

namespace {

const std::filesystem::path cluster_bed = std::filesystem::path(QUICKSAND_SOURCE_DIR) / "tests" / "data" / "cluster_bed.toml";

double highest_top(const Particles& p) {
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.position[i].z() + p.radius[i]);
  return top;
}

ScenePacking fresh_packing(const scene::Scene& scene, const std::string& name) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove(file);
  ScenePacking packing = scene_packing(scene, file);
  // Read back from the file it was saved to.
  ScenePacking read = scene_packing(scene, file);
  std::filesystem::remove(file);
  REQUIRE(read.loaded);
  REQUIRE(read.clusters.size() == packing.clusters.size());
  for (std::size_t c = 0; c < packing.clusters.size(); ++c) CHECK(read.clusters[c].members == packing.clusters[c].members);
  CHECK(difference(read.particles, packing.particles).position == 0.0);
  return packing;
}

}  // namespace

TEST_CASE("a scene's clusters settle as rigid bodies, are kept through the packing file, and rest their weight on the box",
          "[dem][clusters][packing]") {
  const scene::Scene scene = scene::load_scene(cluster_bed);
  const ScenePacking packing = fresh_packing(scene, "quicksand_test_cluster_packing.txt");
  const Particles& p = packing.particles;
  REQUIRE(packing.clusters.size() > 10);
  double area = 0.0, largest_member = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) area += std::numbers::pi * p.radius[i] * p.radius[i];
  for (const Clump& cluster : packing.clusters) {
    REQUIRE(cluster.members.size() == 7);
    // Rigid through the settling: every member d/3 = 2 r from the centre one, to round-off.
    const std::size_t centre = cluster.members[0];
    const double r = p.radius[centre];
    largest_member = std::max(largest_member, r);
    for (std::size_t k = 1; k < 7; ++k) CHECK((p.position[cluster.members[k]] - p.position[centre]).norm() == Approx(2.0 * r).epsilon(1e-9));
  }
  // Clustered grains are 0.75 to 1 mm: members 0.125 to 0.167 mm in radius.
  CHECK(largest_member <= 1e-3 / 6.0 * (1.0 + 1e-12));
  // The members' area is the regions' eps_s: 0.7 x 8 x 6 mm2, to one grain's (the insertion stops
  // at the grain that reaches it).
  CHECK(area == Approx(0.7 * 0.008 * 0.006).margin(std::numbers::pi * 0.25e-6));

  // At rest the box carries the buoyant weight of the discs, clustered or not.
  const double buoyancy = 1.0 - scene.fluid.density / scene.solids[0].density;
  double total_mass = 0.0;
  for (double m : p.mass) total_mass += m;
  DemSettings settings = dem_settings(scene);
  settings.gravity *= buoyancy;
  DemEngine engine(settings, p, packing.clusters);
  const auto [walls_force, bound] = walls_carry(engine, 4000, total_mass);
  CAPTURE(walls_force, bound);
  CHECK(std::abs(walls_force - total_mass * buoyancy * 9.81) <= bound);
  CHECK(bound < 0.01 * total_mass * buoyancy * 9.81);
}

TEST_CASE("a lid presses the inserted clusters down to the regions' top, and the bed then rests on the box",
          "[dem][clusters][packing]") {
  scene::Scene loose = scene::load_scene(cluster_bed);
  const ScenePacking settled = fresh_packing(loose, "quicksand_test_cluster_loose.txt");
  const double settled_top = highest_top(settled.particles);

  // The same solids in a region 3% lower than the bed's top when let fall: the same insertion (its
  // box and its count follow eps_s x height), then the lid.
  scene::Scene dense = loose;
  scene::InitialRegion& region = dense.initial.regions.at(0);
  const double solids = region.eps_s.at(0) * (region.box.max[2] - region.box.min[2]);
  region.box.max[2] = region.box.min[2] + 0.97 * (settled_top - region.box.min[2]);
  region.eps_s[0] = solids / (region.box.max[2] - region.box.min[2]);
  dense.dem.packing.lid = true;
  dense.dem.packing.lid_speed = 0.05;
  const ScenePacking compacted = fresh_packing(dense, "quicksand_test_cluster_dense.txt");
  // From the insertion box's top, solids / insertion_fraction above the floor, to the region's.
  CHECK(compacted.lid_travel == Approx(solids / dense.dem.packing.insertion_fraction - (region.box.max[2] - region.box.min[2])).epsilon(1e-12));
  CHECK(compacted.lid_force > 0.0);
  // Lifted off, the bed springs back by what its contacts were pressed (soft here, k_n = 1e5 N/m);
  // it stays below where the lid started, its clusters whole, at rest on the box.
  CAPTURE(settled_top, region.box.max[2], highest_top(compacted.particles), compacted.lid_force);
  CHECK(highest_top(compacted.particles) < region.box.min[2] + solids / dense.dem.packing.insertion_fraction);
  for (const Clump& cluster : compacted.clusters)
    for (std::size_t k = 1; k < 7; ++k)
      CHECK((compacted.particles.position[cluster.members[k]] - compacted.particles.position[cluster.members[0]]).norm() ==
            Approx(2.0 * compacted.particles.radius[cluster.members[0]]).epsilon(1e-9));
  const double buoyancy = 1.0 - dense.fluid.density / dense.solids[0].density;
  double total_mass = 0.0;
  for (double m : compacted.particles.mass) total_mass += m;
  DemSettings settings = dem_settings(dense);
  settings.gravity *= buoyancy;
  DemEngine engine(settings, compacted.particles, compacted.clusters);
  const auto [walls_force, bound] = walls_carry(engine, 4000, total_mass);
  CHECK(std::abs(walls_force - total_mass * buoyancy * 9.81) <= bound);
  CHECK(bound < 0.01 * total_mass * buoyancy * 9.81);

  // A region that holds less than the insertion: the lid would reach it without touching a grain.
  scene::Scene looser = loose;
  looser.initial.regions.at(0).box.max[2] = region.box.min[2] + solids / 0.2;
  looser.initial.regions.at(0).eps_s[0] = 0.2;
  looser.dem.packing.lid = true;
  looser.dem.packing.lid_speed = 0.05;
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "quicksand_test_cluster_looser.txt";
  std::filesystem::remove(file);
  CHECK_THROWS_WITH(scene_packing(looser, file), Catch::Contains("without touching a grain"));
  std::filesystem::remove(file);
}

TEST_CASE("a wall moved onto a disc presses it against the floor by the two springs in series", "[dem][clusters][walls]") {
  // A weightless disc of radius r between a floor and a lid lowered to a gap 2r - delta: at rest
  // each contact takes delta/2, and the lid carries k_n delta / 2 (linear springs, k_n = 1e5 N/m).
  DemSettings settings = open_box(ContactLaw::linear_spring_dashpot, sand(0.3));
  settings.grains = GrainShape::disc(1e-3);
  settings.gravity.setZero();
  const double r = radius, delta = 1e-6, speed = 1e-3, floor = 0.0;
  settings.walls = {PlaneWall{2, false, floor, 0.0, {}}, PlaneWall{2, true, 0.009, 0.0, {}}};
  const std::size_t lid = 1;
  Particles p;
  p.add_grain(settings.grains, Vector3(0.0, 0.0, floor + r), r, density, 0);
  DemEngine engine(settings, p);
  engine.set_wall_motion(lid, floor + 2.0 * r + 1e-6, -speed);
  const double target = floor + 2.0 * r - delta;
  while (engine.walls()[lid].position > target) {
    const long steps = std::max(1L, static_cast<long>(std::ceil((engine.walls()[lid].position - target) / (speed * engine.time_step()))));
    engine.run(std::min(steps, 100L));
  }
  engine.set_wall_motion(lid, target, 0.0);
  engine.run(20000);
  engine.measure_next_forces();
  engine.step();
  CHECK(engine.walls()[lid].position == target);
  CHECK(engine.wall_forces()[lid].z() == Approx(linear_stiffness * delta / 2.0).epsilon(1e-3));
  CHECK(engine.particles().position[0].z() == Approx(floor + r - delta / 2.0).margin(1e-3 * delta));
}

TEST_CASE("a cluster leaves whole: taking out one member takes out the cluster", "[dem][clusters]") {
  DemSettings settings = open_box(ContactLaw::linear_spring_dashpot, sand(0.3));
  settings.grains = GrainShape::disc(1e-3);
  Particles grains;
  grains.add_grain(settings.grains, Vector3(-4e-3, 0, 0), 0.3e-3, density, 0);
  grains.add_grain(settings.grains, Vector3(0, 0, 0), 1e-3, density, 0);
  grains.add_grain(settings.grains, Vector3(4e-3, 0, 0), 1e-3, density, 0);
  const Clustered clustered = make_clusters(grains, settings.grains, 1.5e-3, 3);
  DemEngine engine(settings, clustered.particles, clustered.clumps);
  REQUIRE(engine.clumps().size() == 2);
  // The second cluster's fourth member flagged: its seven go, the first cluster and the whole disc stay.
  std::vector<bool> out(engine.particles().size(), false);
  out.at(engine.clumps()[1].members[3]) = true;
  const double x_kept = engine.clumps()[0].position.x();
  CHECK(engine.remove_spheres(out) == 7);
  REQUIRE(engine.particles().size() == 8);
  REQUIRE(engine.clumps().size() == 1);
  CHECK(engine.clumps()[0].position.x() == x_kept);
  for (std::size_t i : engine.clumps()[0].members) CHECK(engine.particles().radius[i] == Approx(1e-3 / 3.0).epsilon(1e-14));
  engine.run(10);
  CHECK(engine.particles().size() == 8);
}
