// A CFD-DEM run's checkpoint with clumps: written to checkpoint.h5 and read back, the run made
// from it goes on as the uninterrupted one, bit for bit; a checkpoint without clumps reads as
// none, and one whose clump datasets do not fit is refused, naming the file and the dataset.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "../support/temporary_directory.hpp"
#include "quicksand/coupling/cfd_dem.hpp"
#include "quicksand/dem/clump.hpp"
#include "quicksand/dem/from_scene.hpp"
#include "quicksand/io/checkpoint.hpp"
#include "quicksand/scene/scene.hpp"

#include "column_scene.hpp"

using namespace quicksand;
using Catch::Matchers::Contains;

namespace {

constexpr double rho_s = 2650.0, radius = 0.95e-3;

// Two dumbbells (members 1.2 mm apart, overlapping) and four free spheres in the 8 mm column:
// one dumbbell on the floor with a sphere resting on it, one across the
// periodic face x = 0, the other spheres moving.
struct Bodies {
  dem::Particles spheres;
  std::vector<dem::Clump> clumps;
};
Bodies column_bodies() {
  Bodies b;
  dem::Particles& p = b.spheres;
  const auto dumbbell = [&](const dem::Vector3& centre, const dem::Vector3& velocity, const dem::Vector3& spin) {
    const dem::Vector3 half(0.6e-3, 0.0, 0.0);
    const std::size_t first = p.add_sphere(centre - half, radius, rho_s, 0);
    const std::size_t second = p.add_sphere(centre + half, radius, rho_s, 0);
    for (std::size_t i : {first, second}) {
      p.velocity[i] = velocity + spin.cross(p.position[i] - centre);
      p.angular_velocity[i] = spin;
    }
    b.clumps.push_back(dem::Clump{{first, second}, {}});
  };
  // Each touching contact 1 um deep: settling under its weight, not thrown off a deep overlap.
  const double touching = 2.0 * radius - 1e-6;
  dumbbell({2.0e-3, 2.0e-3, radius - 1e-6}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0});
  dumbbell({0.3e-3, 6.0e-3, 8.0e-3}, {0.05, 0.0, -0.1}, {20.0, 0.0, 10.0});
  p.add_sphere({6.0e-3, 2.0e-3, 4.0e-3}, radius, rho_s, 0, {-0.1, 0.0, -0.1});
  p.add_sphere({2.0e-3, 6.0e-3, 12.0e-3}, radius, rho_s, 0, {0.0, 0.0, -0.2});
  // In the groove of the first dumbbell, on both members.
  p.add_sphere({2.0e-3, 2.0e-3, radius - 1e-6 + std::sqrt(touching * touching - 0.6e-3 * 0.6e-3)}, radius, rho_s, 0);
  p.add_sphere({4.0e-3, 4.0e-3, 16.0e-3}, radius, rho_s, 0, {0.0, 0.0, -0.3});
  return b;
}

}  // namespace

TEST_CASE("a CFD-DEM run with clumps continued from its checkpoint file repeats the uninterrupted run bit for bit",
          "[coupling][cfd-dem][restart]") {
  testing::TemporaryDirectory directory("quicksand_clump_checkpoint");
  const std::filesystem::path path = io::checkpoint_path(directory.path());
  const scene::Scene s = scene::parse_scene(coupling_test::column_scene({}), "column.toml");
  dem::DemSettings settings = dem::dem_settings(s);
  settings.energy_budget = true;
  const Bodies bodies = column_bodies();
  coupling::CfdDem uninterrupted(PETSC_COMM_WORLD, s, settings, bodies.spheres, {}, bodies.clumps);
  const long dem_steps = std::lround(5e-4 / uninterrupted.dem().time_step());
  const int fluid_steps = 6;
  for (int step = 0; step < fluid_steps; ++step) REQUIRE(uninterrupted.advance(dem_steps).converged);
  io::CheckpointRecord written;
  uninterrupted.save(written);
  io::write_checkpoint(path, PETSC_COMM_WORLD, written, uninterrupted.checkpoint_vectors());
  REQUIRE(uninterrupted.dem().clumps().size() == 2);
  for (int step = 0; step < fluid_steps; ++step) REQUIRE(uninterrupted.advance(dem_steps).converged);

  const io::CheckpointRecord record = io::read_checkpoint_record(path, PETSC_COMM_WORLD);
  for (const auto& [name, values] : written.all_numbers())
    if (name.starts_with("dem.clump_")) {
      CAPTURE(name);
      CHECK(record.numbers(name) == values);
    }
  coupling::CfdDem restarted(PETSC_COMM_WORLD, s, settings, coupling::CfdDem::saved_particles(record));
  io::read_checkpoint_vectors(path, PETSC_COMM_WORLD, restarted.checkpoint_vectors());
  restarted.resume(record);
  for (int step = 0; step < fluid_steps; ++step) REQUIRE(restarted.advance(dem_steps).converged);

  const dem::DemEngine& a = uninterrupted.dem();
  const dem::DemEngine& b = restarted.dem();
  REQUIRE(a.contact_count() > 0);
  CHECK(b.time() == a.time());
  CHECK(b.particles().id == a.particles().id);
  CHECK(b.particles().position == a.particles().position);
  CHECK(b.particles().velocity == a.particles().velocity);
  CHECK(b.particles().angular_velocity == a.particles().angular_velocity);
  REQUIRE(b.clumps().size() == a.clumps().size());
  for (std::size_t c = 0; c < a.clumps().size(); ++c) {
    CAPTURE(c);
    CHECK(b.clumps()[c].members == a.clumps()[c].members);
    CHECK(b.clumps()[c].position == a.clumps()[c].position);
    CHECK(b.clumps()[c].velocity == a.clumps()[c].velocity);
    CHECK(b.clumps()[c].orientation.coeffs() == a.clumps()[c].orientation.coeffs());
    CHECK(b.clumps()[c].angular_momentum == a.clumps()[c].angular_momentum);
  }
  CHECK(b.budget_state().to_values() == a.budget_state().to_values());
  for (std::size_t cell = 0; cell < 24; ++cell) CHECK(restarted.fluid().pressure(cell) == uninterrupted.fluid().pressure(cell));
}

TEST_CASE("a checkpoint's clump datasets: none read as no clumps, ones that do not fit are refused by name",
          "[coupling][cfd-dem][restart]") {
  const scene::Scene s = scene::parse_scene(coupling_test::column_scene({}), "column.toml");
  const Bodies bodies = column_bodies();
  coupling::CfdDem run(PETSC_COMM_WORLD, s, dem::dem_settings(s), bodies.spheres, {}, bodies.clumps);
  io::CheckpointRecord record;
  run.save(record);
  record.file = "/runs/column/checkpoint.h5";
  const std::size_t spheres = bodies.spheres.size();
  REQUIRE(spheres == 8);
  REQUIRE(coupling::CfdDem::saved_clumps(record, spheres).size() == 2);

  // A checkpoint of a run without clumps, or one written before clumps were saved.
  io::CheckpointRecord without;
  for (const auto& [name, values] : record.all_numbers())
    if (!name.starts_with("dem.clump_")) without.set(name, values);
  CHECK(coupling::CfdDem::saved_clumps(without, spheres).empty());

  const auto refused = [&](const std::string& name, std::vector<double> values, const std::string& message) {
    io::CheckpointRecord broken = record;
    broken.set(name, std::move(values));
    CAPTURE(name);
    CHECK_THROWS_WITH(coupling::CfdDem::saved_clumps(broken, spheres),
                      Contains("/runs/column/checkpoint.h5") && Contains(name) && Contains(message));
  };
  std::vector<double> members = record.numbers("dem.clump_members");
  members[3] = static_cast<double>(spheres);
  refused("dem.clump_members", members, "holds 8 as the index of one of 8 spheres");
  members = record.numbers("dem.clump_members");
  members[2] = members[0];
  refused("dem.clump_members", members, "clump 1 names sphere 0 of clump 0");
  {
    io::CheckpointRecord broken = record;
    broken.set("dem.clump_member_count", {2.0, 3.0});  // one member more than dem.clump_members holds
    CHECK_THROWS_WITH(coupling::CfdDem::saved_clumps(broken, spheres),
                      Contains("/runs/column/checkpoint.h5: the checkpoint's dem.clump_members holds 4 values for 5 clump members (1 each)"));
  }
  refused("dem.clump_member_count", {2.0, 0.0}, "holds 0 as a clump's member count");
  refused("dem.clump_member_count", {2.0, 1.5}, "holds 1.5 as a clump's member count");
  std::vector<double> orientation = record.numbers("dem.clump_orientation");
  orientation.pop_back();
  refused("dem.clump_orientation", orientation, "holds 7 values for 2 clumps (4 each)");
  refused("dem.clump_mass", {record.numbers("dem.clump_mass")[0], -1.0}, "clump 1 has a mass that is not positive");
  std::vector<double> images = record.numbers("dem.clump_images");
  images.push_back(0.0);
  refused("dem.clump_images", images, "holds 13 values for 4 clump members (3 each)");
  // A dataset missing beside the others is named as the record names a missing entry.
  io::CheckpointRecord partial;
  for (const auto& [name, values] : record.all_numbers())
    if (name != "dem.clump_torque") partial.set(name, values);
  partial.file = record.file;
  CHECK_THROWS_WITH(coupling::CfdDem::saved_clumps(partial, spheres), Contains("/runs/column/checkpoint.h5") && Contains("dem.clump_torque"));
}
