#pragma once
// Preparing a packing: random insertion without overlap, settling under gravity, and a file to
// keep the result in.
#include <cstdint>
#include <filesystem>

#include "quicksand/dem/clump.hpp"
#include "quicksand/dem/domain.hpp"
#include "quicksand/dem/engine.hpp"
#include "quicksand/dem/particles.hpp"
#include "quicksand/dem/size_sampler.hpp"

namespace quicksand::dem {

struct InsertionRegion {
  Vector3 low, high;  // [m]
};

// Random sequential insertion: diameters are drawn from `sizes` until the spheres' volume reaches
// `solids_fraction` of the region's, then placed largest first at random points where they
// overlap nothing (minimum image on the domain's periodic axes). A sphere lies wholly inside the
// region, except along a periodic axis that the region spans end to end. Random sequential
// addition jams near a solids fraction of 0.38 for equal spheres (Feder 1980, J. Theor. Biol.
// 87, 237); somewhat below, up to `attempts` tries per sphere, it succeeds. Throws
// std::runtime_error naming the sphere that found no place.
Particles insert_random(const Domain& domain, const InsertionRegion& region, const SizeSampler& sizes, double density,
                        int material, double solids_fraction, std::uint64_t seed, int attempts = 10000);
// The same with exactly `count` spheres, whatever fraction of the region they fill.
Particles insert_random_count(const Domain& domain, const InsertionRegion& region, const SizeSampler& sizes, double density,
                              int material, std::size_t count, std::uint64_t seed, int attempts = 10000);

// Step until the kinetic energy (translation and rotation) is below `kinetic_energy` [J], checked
// every `check_every` steps, or until `max_time` of simulated time has passed. True if settled.
// The check starts after `min_time`: grains let go at rest are slow for a while whatever the
// time step, and a bed just starting to fall is not at rest (give the time a grain takes to fall
// through the insertion box, sqrt(2 h / g)).
bool settle(DemEngine& engine, double kinetic_energy, double max_time, int check_every = 100, double min_time = 0.0);

// A packing file: text, one sphere per line, every number as the shortest decimal that reads
// back to the same double (so a saved packing reloads bit for bit), then the contacts'
// tangential springs:
//   # quicksand DEM packing 2
//   # made from: <what the packing was made from, one line; may be empty>
//   # id material radius[m] mass[kg] inertia[kg m2] x y z[m] vx vy vz[m/s] wx wy wz[rad/s]
//   <count>
//   <count lines of the 15 columns>
//   # contacts: id_first id_second xi_x xi_y xi_z[m]
//   <count>
//   <count lines>
//   # wall contacts: id wall xi_x xi_y xi_z[m]
//   <count>
//   <count lines>
//   # clumps: members id...
//   <count>
//   <count lines: the member count, then the members' ids>
// Version 1 files (no provenance line, no contacts) and version 2 files (no clumps) are read too.
// The clumps are the bodies the packing was made with (clustered grains), not a scene's
// structures, which are known by their material.
void save_packing(const std::filesystem::path& file, const Particles& particles, const ContactHistory& history = {},
                  const std::string& made_from = "", const std::vector<Clump>& clumps = {});
struct PackingFile {
  Particles particles;
  ContactHistory history;    // none in a version 1 file
  std::string made_from;     // empty in a version 1 file
  std::vector<Clump> clumps; // their members as indices into particles; none before version 3
};
// Throws std::runtime_error naming the file and line of anything it cannot read.
PackingFile read_packing_file(const std::filesystem::path& file);
Particles load_packing(const std::filesystem::path& file);               // read_packing_file's particles
ContactHistory load_contact_history(const std::filesystem::path& file);  // and its springs

}  // namespace quicksand::dem
