// The DEM benchmark: particle-steps per second on LIGGGHTS's reference scene, a settled bed of
// 10,000 spheres (diameters uniform in 0.6-1.4 mm, 2650 kg/m3) in a 16 x 16 mm box periodic in
// x and y, on a floor, under gravity:
//   (a) Hertz-Mindlin, E = 8 MPa, nu = 0.3, mu = 0.5, e = 0.6, constant-torque rolling mu_r = 0.1,
//       dt = 2e-6 s;
//   (b) linear spring-dashpot, k_n = k_t = 1e5 N/m, the same mu, e, mu_r, dt = 2e-7 s.
// The settled beds are made here (insertion and settling, not timed) and kept in the cache folder.
//
//   quicksand_dem_benchmark [--cache DIR] [--steps-hertz N] [--steps-linear N] [--spheres N] [--repeats N]
//                           [--threads 1,2] [--skin FRACTION_OF_THE_LARGEST_DIAMETER] [--energy-budget]
// --energy-budget times the steps with DemSettings::energy_budget on (the beds are made without).
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "quicksand/dem/engine.hpp"
#include "quicksand/dem/packing.hpp"

using namespace quicksand::dem;

namespace {

constexpr double side = 16e-3;
constexpr double gravity = 9.81;
constexpr double density = 2650.0;
// Neighbour-list skin as a fraction of the largest diameter (1.4 mm); 0.3 is the scene default.
double skin_fraction = 0.3;
// The timed steps keep the energy budget.
bool energy_budget = false;

Material benchmark_sand(ContactLaw law, double linear_stiffness = 1e5) {
  Material m;
  m.density = density;
  m.youngs_modulus = 8e6;
  m.poisson_ratio = 0.3;
  m.normal_stiffness = law == ContactLaw::linear_spring_dashpot ? linear_stiffness : 0.0;
  m.tangential_stiffness = m.normal_stiffness;
  m.friction = 0.5;
  m.rolling_friction = 0.1;
  m.restitution = 0.6;
  return m;
}

DemSettings benchmark_settings(ContactLaw law, double dt, double linear_stiffness = 1e5) {
  DemSettings s;
  s.contact_law = law;
  s.materials = {benchmark_sand(law, linear_stiffness)};
  s.wall_material = s.materials[0];
  s.rolling_resistance = true;
  s.domain.origin = Vector3::Zero();
  s.domain.length = Vector3(side, side, 0.1);
  s.domain.periodic = {true, true, false};
  s.walls = {PlaneWall{2, false, 0.0, 0.0, {}}};
  s.gravity = Vector3(0, 0, -gravity);
  s.time_step = dt;
  s.skin = skin_fraction * 1.4e-3;
  return s;
}

double wall_seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double mean_sphere_mass(const Particles& p) {
  double m = 0.0;
  for (double x : p.mass) m += x;
  return m / static_cast<double>(p.size());
}

// At rest: the kinetic energy below `fraction` of one mean sphere's m g d per sphere.
double rest_energy(const Particles& p, double fraction = 1e-4) {
  return fraction * mean_sphere_mass(p) * gravity * 1e-3 * static_cast<double>(p.size());
}

// Insert at solids fraction 0.3 in a column tall enough, settle with Hertz at 5e-6 s.
Particles settled_hertz_bed(std::size_t spheres) {
  const SizeSampler sizes(quicksand::scene::SizeDistribution{{0.6e-3, 1.4e-3}, {1.0}});
  const DemSettings settings = benchmark_settings(ContactLaw::hertz_mindlin, 5e-6);
  // Mean sphere volume pi/6 <d^3>, <d^3> = (1.4^4 - 0.6^4)/(4 x 0.8) mm3 = 1.16 mm3.
  const double height = static_cast<double>(spheres) * 3.14159 / 6.0 * 1.16e-9 / (0.3 * side * side);
  const auto start = std::chrono::steady_clock::now();
  Particles inserted = insert_random_count(settings.domain, InsertionRegion{Vector3::Zero(), Vector3(side, side, height)}, sizes,
                                           density, 0, spheres, 2026);
  std::printf("inserted %zu spheres in a %.1f mm column (%.1f s)\n", inserted.size(), height * 1e3, wall_seconds(start));
  DemEngine engine(settings, std::move(inserted));
  const bool rested = settle(engine, rest_energy(engine.particles()), 1.0, 1000);
  std::printf("settled (Hertz, dt 5e-6 s): %s after %.3f s simulated, %.1f s wall, coordination %.2f\n",
              rested ? "at rest" : "NOT at rest", engine.time(), wall_seconds(start), engine.coordination_number());
  return engine.particles();
}

// The Hertz bed's overlaps (~microns) would be huge for k_n = 1e5 N/m: stiffen the springs step by
// step from 100 N/m (near Hertz's secant stiffness at those overlaps), letting the bed relax at each.
Particles settled_linear_bed(const Particles& hertz_bed) {
  const auto start = std::chrono::steady_clock::now();
  Particles bed = hertz_bed;
  for (double k = 100.0;; k = std::min(1e5, 2.0 * k)) {
    const DemSettings trial = benchmark_settings(ContactLaw::linear_spring_dashpot, 0.0, k);
    const double dt = std::min(5e-6, 0.2 * characteristic_contact_time(trial, bed));
    DemEngine engine(benchmark_settings(ContactLaw::linear_spring_dashpot, dt, k), std::move(bed));
    // The last, stiff stage must be still: its overlaps under the bed's weight are nanometres, and a
    // sphere vibrating at 1e-3 m/s (1e-4 m g d) would open and close its contacts.
    const bool last = k >= 1e5;
    const bool rested = settle(engine, rest_energy(engine.particles(), last ? 1e-9 : 1e-4), last ? 0.03 : 0.02, 500);
    std::printf("  k_n = %8.0f N/m, dt %.2e s: %s after %.4f s, coordination %.2f\n", k, dt, rested ? "at rest" : "not at rest",
                engine.time(), engine.coordination_number());
    bed = engine.particles();
    if (k >= 1e5) break;
  }
  std::printf("stiffened to the linear law in %.1f s wall\n", wall_seconds(start));
  return bed;
}

Particles cached(const std::filesystem::path& file, const std::function<Particles()>& make) {
  if (std::filesystem::exists(file)) {
    std::printf("packing from %s\n", file.c_str());
    return load_packing(file);
  }
  Particles p = make();
  std::filesystem::create_directories(file.parent_path());
  save_packing(file, p);
  return p;
}

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Time `steps` steps `repeats` times from the same bed; report the fastest (the run least
// disturbed by whatever else the machine does), with wall and CPU rates.
void measure(const std::string& name, DemSettings settings, const Particles& bed, long steps, int repeats, double liggghts,
             int threads) {
  settings.threads = threads;
  settings.energy_budget = energy_budget;
  double best_wall = 1e300;
  std::string report;
  const auto print = [&report](const char* format, auto... values) {
    char line[512];
    std::snprintf(line, sizeof line, format, values...);
    report += line;
  };
  for (int r = 0; r < repeats; ++r) {
    DemEngine engine(settings, bed);
    engine.run(200);  // the first list builds and cache warm-up, not timed
    const DemStatistics before = engine.statistics();
    double coordination = 0.0;
    int samples = 0;
    const double cpu_start = cpu_seconds();
    const auto start = std::chrono::steady_clock::now();
    for (long done = 0; done < steps; done += 100) {
      engine.run(100);
      coordination += engine.coordination_number();
      ++samples;
    }
    const double wall = wall_seconds(start);
    const double cpu = cpu_seconds() - cpu_start;
    if (wall >= best_wall) continue;
    best_wall = wall;
    report.clear();
    const DemStatistics& after = engine.statistics();
    const double n = static_cast<double>(engine.particles().size());
    const double particle_steps = n * static_cast<double>(after.steps - before.steps);
    const double neighbour = after.neighbour_seconds - before.neighbour_seconds;
    const double contacts = after.contact_seconds - before.contact_seconds;
    const double integration = after.integration_seconds - before.integration_seconds;
    const double accounted = neighbour + contacts + integration;
    print("\n== %s, dt %.1e s, %ld steps, %d thread%s%s (fastest of %d)\n", name.c_str(), engine.time_step(),
                after.steps - before.steps, threads, threads > 1 ? "s" : "", energy_budget ? ", energy budget on" : "", repeats);
    print("particle-steps/s      %.3e wall, %.3e per CPU second   (LIGGGHTS 3.8, one core: %.1e; ratio %.2f)\n",
          particle_steps / wall, particle_steps / cpu, liggghts, particle_steps / wall / liggghts);
    print("time split            neighbour search %.1f%%, contacts %.1f%%, integration %.1f%%, other %.1f%%\n",
                100 * neighbour / wall, 100 * contacts / wall, 100 * integration / wall, 100 * (wall - accounted) / wall);
    print("coordination number   %.2f (mean of %d samples; sphere-sphere contacts only)\n", coordination / samples, samples);
    print("neighbour list        %ld builds (%ld sorts by cell), %zu pairs listed, %.2f per sphere, skin %.2f mm\n",
                after.list_builds - before.list_builds, after.sorts - before.sorts, engine.neighbour_list().pair_count(),
                static_cast<double>(engine.neighbour_list().pair_count()) / n, engine.neighbour_list().skin() * 1e3);
  }
  std::fputs(report.c_str(), stdout);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path cache = "build/benchmark_dem";
  long steps_hertz = 5000, steps_linear = 5000;
  int repeats = 2;
  std::vector<int> thread_counts{1, 2};
  std::size_t spheres = 10000;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    const auto value = [&]() -> std::string {
      if (a + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++a];
    };
    if (arg == "--cache") cache = value();
    else if (arg == "--steps-hertz") steps_hertz = std::stol(value());
    else if (arg == "--steps-linear") steps_linear = std::stol(value());
    else if (arg == "--spheres") spheres = std::stoul(value());
    else if (arg == "--repeats") repeats = std::stoi(value());
    else if (arg == "--skin") skin_fraction = std::stod(value());
    else if (arg == "--energy-budget") energy_budget = true;
    else if (arg == "--threads") {
      thread_counts.clear();
      std::stringstream list(value());
      for (std::string item; std::getline(list, item, ',');) thread_counts.push_back(std::stoi(item));
    }
    else {
      std::cerr << "usage: quicksand_dem_benchmark [--cache DIR] [--steps-hertz N] [--steps-linear N] [--spheres N] [--repeats N] [--threads 1,2] [--skin 0.3] [--energy-budget]\n";
      return 2;
    }
  }
  const std::string tag = std::to_string(spheres);
  const Particles hertz_bed = cached(cache / ("hertz_bed_" + tag + ".txt"), [&] { return settled_hertz_bed(spheres); });
  const Particles linear_bed = cached(cache / ("linear_bed_" + tag + ".txt"), [&] { return settled_linear_bed(hertz_bed); });
  std::printf("machine: %u hardware threads; load average when the timing started: ", std::thread::hardware_concurrency());
  {
    std::ifstream load("/proc/loadavg");
    std::string first;
    load >> first;
    std::printf("%s\n", first.c_str());
  }
  for (int threads : thread_counts) {
    measure("(a) Hertz-Mindlin, rolling resistance", benchmark_settings(ContactLaw::hertz_mindlin, 2e-6), hertz_bed, steps_hertz,
            repeats, 4.4e6, threads);
    measure("(b) linear spring-dashpot, rolling resistance", benchmark_settings(ContactLaw::linear_spring_dashpot, 2e-7),
            linear_bed, steps_linear, repeats, 5.4e6, threads);
  }
  // What sorting by cell buys: the same Hertz run with the spheres left in their insertion order
  // (random in space: largest first).
  DemSettings unsorted = benchmark_settings(ContactLaw::hertz_mindlin, 2e-6);
  unsorted.sort_every = 0;
  Particles shuffled = hertz_bed;
  {
    // The cached bed was saved sorted: put it back into id order, the order of insertion.
    std::vector<std::size_t> by_id(shuffled.size());
    for (std::size_t i = 0; i < shuffled.size(); ++i) by_id[static_cast<std::size_t>(shuffled.id[i])] = i;
    shuffled.permute(by_id);
  }
  measure("(a) without sorting by cell, spheres in insertion order", unsorted, shuffled, steps_hertz / 2, repeats, 4.4e6, 1);
  return 0;
}
