#include "quicksand/dem/from_scene.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>
#include <system_error>

#include "quicksand/dem/clusters.hpp"
#include "quicksand/dem/packing.hpp"
#include "quicksand/dem/structure.hpp"
#include "quicksand/errors.hpp"
#include "quicksand/format.hpp"

namespace quicksand::dem {
namespace {

Material material_of(const scene::DemMaterial& dem, double density, double restitution) {
  Material m;
  m.density = density;
  m.youngs_modulus = dem.youngs_modulus;
  m.poisson_ratio = dem.poisson_ratio;
  m.normal_stiffness = dem.normal_stiffness;
  m.tangential_stiffness = dem.tangential_stiffness;
  m.friction = dem.friction_coefficient;
  m.rolling_friction = dem.rolling_friction;
  m.restitution = restitution;
  return m;
}

}  // namespace

GrainShape grain_shape(const scene::Scene& scene) {
  return scene.dem.grains == scene::GrainKind::disc ? GrainShape::disc(scene.domain.length[1]) : GrainShape{};
}

SizeSampler size_sampler(const scene::SolidPhase& phase, const GrainShape& shape, double clusters_from) {
  return phase.size_distribution ? SizeSampler(*phase.size_distribution, shape, clusters_from)
                                 : SizeSampler::single(phase.diameter, shape, clusters_from);
}

SizeSampler size_sampler(const scene::Scene& scene, std::size_t phase) {
  return size_sampler(scene.solids.at(phase), grain_shape(scene), scene.dem.clusters_from);
}

double scene_contact_time(const scene::Scene& scene, const DemSettings& settings) {
  Particles smallest;
  for (std::size_t phase = 0; phase < scene.solids.size(); ++phase)
    smallest.add_grain(settings.grains, Vector3::Zero(), 0.5 * size_sampler(scene, phase).smallest_particle_diameter(), scene.solids[phase].density,
                        static_cast<int>(phase));
  for (std::size_t s = 0; s < scene.dem.structures.size(); ++s) {
    const StructureSpheres shell = box_shell(scene.dem.structures[s]);
    smallest.add_sphere(Vector3::Zero(), shell.radius, shell.density, structure_material(scene, s));
  }
  return characteristic_contact_time(settings, smallest);
}

DemSettings dem_settings(const scene::Scene& scene) {
  if (scene.domain.dimension != 3) throw std::invalid_argument("the DEM engine needs a 3D domain");
  if (scene.solids.empty()) throw std::invalid_argument("the DEM engine needs a solid phase");
  DemSettings s;
  const std::string& law = scene.closures.contact.model;
  if (law == "hertz-mindlin")
    s.contact_law = ContactLaw::hertz_mindlin;
  else if (law == "linear-spring-dashpot")
    s.contact_law = ContactLaw::linear_spring_dashpot;
  else
    throw std::invalid_argument("the DEM engine needs a contact law, not \"" + law + "\"");
  double largest_diameter = 0.0;
  for (std::size_t phase = 0; phase < scene.solids.size(); ++phase) {
    s.materials.push_back(material_of(scene.solids[phase].dem, scene.solids[phase].density, scene.solids[phase].restitution));
    largest_diameter = std::max(largest_diameter, size_sampler(scene, phase).largest_particle_diameter());
  }
  // Each structure's spheres: the solid's contact properties at the structure's own density.
  for (const scene::Structure& structure : scene.dem.structures)
    s.materials.push_back(material_of(scene.solids.front().dem, box_shell(structure).density, scene.solids.front().restitution));
  s.wall_material = material_of(scene.dem.wall, scene.solids.front().density, scene.solids.front().restitution);
  s.rolling_resistance = scene.closures.rolling_resistance.model != "none";
  s.grains = grain_shape(scene);
  for (int a = 0; a < 3; ++a) {
    s.domain.origin[a] = scene.domain.origin[a];
    // The headroom above the mesh (dem.headroom) is the DEM's.
    s.domain.length[a] = scene.domain.length[a] + (a == 2 ? scene.dem.headroom : 0.0);
    s.domain.periodic[a] = scene.domain.periodic[a];
    s.gravity[a] = scene.domain.gravity[a];
    // Discs fill their slab across y: no wall there.
    if (scene.domain.periodic[a] || (a == 1 && s.grains.is_disc())) continue;
    for (bool high : {false, true}) {
      PlaneWall wall{a, high, s.domain.origin[a] + (high ? s.domain.length[a] : 0.0), 0.0, {}};
      // The patches that let sand through are openings: an outflow, an inflow without a screen.
      // Above a headroom the top is closed: the mesh's top patches open into the headroom.
      bool whole_side_open = false;
      const bool under_headroom = a == 2 && high && scene.dem.headroom > 0.0;
      for (const scene::Patch& patch : scene.patches) {
        if (under_headroom) break;
        const bool open = patch.type == scene::PatchType::pressure_outflow ||
                          (patch.type == scene::PatchType::pressure_inflow && patch.solids_pass);
        if (!open || patch.axis != a || patch.high_side != high) continue;
        wall.openings.push_back({patch.range_a, patch.range_b});
        const int first = a == 0 ? 1 : 0, second = a == 2 ? 1 : 2;
        const auto spans = [&](const std::array<double, 2>& range, int along) {
          const double low = scene.domain.origin[along], length = scene.domain.length[along];
          return range[0] <= low + 1e-12 * length && range[1] >= low + length * (1.0 - 1e-12);
        };
        whole_side_open = whole_side_open || (spans(patch.range_a, first) && spans(patch.range_b, second));
      }
      if (!whole_side_open) s.walls.push_back(wall);
    }
  }
  s.time_step = scene.dem.time_step;
  s.time_step_safety = scene.dem.time_step_safety;
  s.skin = scene.dem.skin * largest_diameter;
  s.energy_budget = scene.dem.energy_budget;
  return s;
}

}  // namespace quicksand::dem

namespace quicksand::dem {
namespace {

std::string number_text(double value) { return formatted("%.4g", value); }

// Makes the packing of scene_packing's comment.
ScenePacking make_packing(const scene::Scene& scene) {
  const auto started = std::chrono::steady_clock::now();
  const std::string file = scene.file.string();
  const scene::SolidPhase& phase = scene.solids.front();
  DemSettings settings = dem_settings(scene);
  const double domain_top = settings.domain.origin.z() + settings.domain.length.z();

  // Each region's spheres, inserted above its bottom; the boxes must not overlap.
  Particles particles;
  std::vector<InsertionRegion> boxes;
  double insertion_top = domain_top;
  const SizeSampler sizes = size_sampler(scene, 0);
  for (std::size_t r = 0; r < scene.initial.regions.size(); ++r) {
    const scene::InitialRegion& region = scene.initial.regions[r];
    const double eps_s = region.eps_s.empty() ? 0.0 : region.eps_s.front();
    if (eps_s <= 0.0) continue;
    InsertionRegion box;
    for (int a = 0; a < 3; ++a) {
      box.low[a] = region.box.min[static_cast<std::size_t>(a)];
      box.high[a] = region.box.max[static_cast<std::size_t>(a)];
    }
    box.high.z() = box.low.z() + (box.high.z() - box.low.z()) * eps_s / scene.dem.packing.insertion_fraction;
    for (const InsertionRegion& other : boxes)
      if ((box.low.array() < other.high.array()).all() && (other.low.array() < box.high.array()).all())
        throw InputError({file}, "initial.regions[" + std::to_string(r) + "]", "\"" + region.name + "\"",
                         "its insertion box (its cross-section, " + number_text(box.high.z() - box.low.z()) +
                             " m tall at dem.packing.insertion_fraction) overlaps an earlier region's",
                         "regions with solids far enough apart, one above the other, or a single region");
    boxes.push_back(box);
    insertion_top = std::max(insertion_top, box.high.z());
  }
  if (boxes.empty())
    throw InputError({file}, "initial.regions", "", "no region holds solids: a CFD-DEM run has no particles to start from",
                     "an [[initial.regions]] entry with eps_s > 0");
  // The settling box: the scene's, as tall as the insertion needs, and closed on every
  // non-periodic side (the bed is made on a closed floor; the scene's openings open for the run).
  Domain box = settings.domain;
  box.length.z() = insertion_top - box.origin.z();
  settings.walls.clear();
  for (int a = 0; a < 3; ++a)
    if (!box.periodic[static_cast<std::size_t>(a)] && !(a == 1 && settings.grains.is_disc()))
      for (bool high : {false, true}) settings.walls.push_back(PlaneWall{a, high, box.origin[a] + (high ? box.length[a] : 0.0), 0.0, {}});
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    const double fraction = scene.dem.packing.insertion_fraction;
    Particles inserted;
    try {
      inserted = insert_random(box, boxes[b], sizes, phase.density, 0, fraction, scene.dem.packing.seed + b);
    } catch (const std::runtime_error& error) {
      throw InputError({file}, "dem.packing.insertion_fraction", number_text(fraction), error.what(),
                       "a looser insertion (random insertion jams near 0.38; 0.3 is safe)");
    }
    for (std::size_t i = 0; i < inserted.size(); ++i)
      particles.add_grain(settings.grains, inserted.position[i], inserted.radius[i], phase.density, 0);
  }
  // The large grains as clusters of seven discs, placed where the whole grain was inserted.
  std::vector<Clump> clusters;
  if (scene.dem.clusters_from > 0.0) {
    Clustered clustered = make_clusters(particles, settings.grains, scene.dem.clusters_from, scene.dem.packing.seed);
    particles = std::move(clustered.particles);
    clusters = std::move(clustered.clumps);
  }

  // Settling in still water: buoyant gravity, the packing friction; the run's energy budget
  // begins with the run.
  const double buoyancy = 1.0 - scene.fluid.density / phase.density;
  settings.gravity *= buoyancy;
  settings.energy_budget = false;
  settings.domain = box;
  if (scene.dem.packing.friction >= 0.0) {
    for (Material& m : settings.materials) m.friction = scene.dem.packing.friction;
    settings.wall_material.friction = scene.dem.packing.friction;
  }
  ScenePacking result;
  // Seed 004's compaction (its Sec. 4.1 (3)): the grains as inserted, weightless, pressed by the
  // settling box's top, lowered at dem.packing.lid_speed, until it stands at the regions' top,
  // where they hold the regions' eps_s; held there until they are at rest; lifted at the same speed
  // until it touches nothing; and the bed then settled under its weight. Weightless, the grains
  // stay mixed as they were inserted: let fall (without the lid) the fine ones run down into the
  // coarse ones' voids, and seed 004's fine soil packs to 2.0 g/cm3 whatever its friction, above
  // every dry density the seed asks (1.78 to 1.90). Lifted, the lid leaves a bed that settles
  // again under its weight, by a few per cent (validation/landslide_dam/README.md).
  double regions_top = -std::numeric_limits<double>::infinity();
  for (const scene::InitialRegion& region : scene.initial.regions)
    if (!region.eps_s.empty() && region.eps_s.front() > 0.0) regions_top = std::max(regions_top, region.box.max[2]);
  const auto press_with_lid = [&](std::optional<DemEngine>& engine, const auto& come_to_rest) {
    const double speed = scene.dem.packing.lid_speed;
    const DemSettings weighing = engine->settings();
    std::size_t lid = weighing.walls.size();
    for (std::size_t w = 0; w < weighing.walls.size(); ++w)
      if (weighing.walls[w].axis == 2 && weighing.walls[w].high_side) lid = w;
    // From the top of the boxes the grains were inserted into (the settling box may reach higher,
    // to the domain's top and its headroom).
    double start = -std::numeric_limits<double>::infinity();
    for (const InsertionRegion& inserted : boxes) start = std::max(start, inserted.high.z());
    const auto remake = [&](const DemSettings& with) {
      const Particles grains = engine->particles();  // copies: the engine is made anew
      const ContactHistory springs = engine->contact_history();
      std::vector<Clump> bodies;
      for (const ClumpState& body : engine->clumps()) bodies.push_back(Clump{body.members, std::nullopt});
      const double lid_at = engine->walls()[lid].position;
      engine.emplace(with, grains, std::move(bodies));
      engine->restore_contact_history(springs);
      engine->set_wall_motion(lid, lid_at, 0.0);
    };
    DemSettings weightless = weighing;
    weightless.gravity.setZero();
    remake(weightless);
    const double time = engine->time(), dt = engine->time_step();
    // Down to the regions' top, the last step cut to land on it.
    engine->set_wall_motion(lid, start, -speed);
    double lid_force = 0.0;
    for (double at = start; at > regions_top;) {
      const long steps = std::max(1L, std::min(100L, static_cast<long>(std::ceil((at - regions_top) / (speed * dt)))));
      engine->measure_next_forces();
      engine->run(steps);
      lid_force = std::max(lid_force, std::abs(engine->wall_forces().at(lid).z()));
      at = engine->walls()[lid].position;
      if (engine->time() - time > scene.dem.packing.max_time)
        throw InputError({file}, "dem.packing.max_time", number_text(scene.dem.packing.max_time),
                         "the compaction lid did not reach the regions' top in that time (it is at z = " + number_text(at) + " m)",
                         "a longer dem.packing.max_time, or a faster dem.packing.lid_speed");
    }
    if (!(lid_force > 0.0))
      throw InputError({file}, "dem.packing.compaction", "\"lid\"",
                       "the lid reached the regions' top, z = " + number_text(regions_top) +
                           " m, without touching a grain: the regions' eps_s is below the inserted one (dem.packing.insertion_fraction)",
                       "a region's eps_s above dem.packing.insertion_fraction, or no compaction");
    // The lid's way down and up is settling time too, as the packing's summary counts it.
    const auto count_time = [&](double since, long steps_since) {
      result.settle_time += engine->time() - since;
      result.settle_steps += engine->statistics().steps - steps_since;
    };
    count_time(time, 0);
    result.lid_force = lid_force;
    result.lid_travel = start - regions_top;
    engine->set_wall_motion(lid, regions_top, 0.0);
    come_to_rest(*engine, 0.0, "the bed under the lid");
    // Lifted until it touches nothing, then out of the way; the weight back on.
    engine->set_wall_motion(lid, regions_top, speed);
    const double lifted_at = engine->time();
    const long lifted_steps = engine->statistics().steps;
    for (bool touching = true; touching;) {
      engine->measure_next_forces();
      engine->run(100);
      touching = engine->wall_forces().at(lid).squaredNorm() > 0.0;
      if (touching && engine->time() - time > 2.0 * scene.dem.packing.max_time)
        throw InputError({file}, "dem.packing.max_time", number_text(scene.dem.packing.max_time),
                         "the bed followed the lid up for that time (it is at z = " + number_text(engine->walls()[lid].position) + " m)",
                         "a longer dem.packing.max_time, or a slower dem.packing.lid_speed");
    }
    count_time(lifted_at, lifted_steps);
    engine->set_wall_motion(lid, engine->settings().walls.at(lid).position, 0.0);
    remake(weighing);
    // Let go at rest, the bed is slow at first whatever it will do: at rest only after the time a
    // grain takes to fall through it.
    come_to_rest(*engine, std::sqrt(2.0 * (regions_top - box.origin.z()) / weighing.gravity.norm()), "the compacted bed");
  };
  // Settles `spheres` (with `clumps`) in the settling box into result: the particles and the
  // springs the run keeps.
  const std::vector<PlaneWall> run_walls = dem_settings(scene).walls;
  const auto settle_in_box = [&](Particles spheres, std::vector<Clump> clumps, bool compact, const std::string& what) {
    double rest_energy = 0.0;
    for (std::size_t i = 0; i < spheres.size(); ++i)
      rest_energy += spheres.mass[i] * settings.gravity.norm() * 2.0 * spheres.radius[i];
    rest_energy *= scene.dem.packing.rest_energy;
    try {
      std::optional<DemEngine> settling;
      settling.emplace(settings, std::move(spheres), std::move(clumps));
      // At rest only once the grains had time to fall through the settling box: at a small time
      // step the first checks would find a bed just let go below any rest energy.
      const double fall_time = std::sqrt(2.0 * box.length.z() / settings.gravity.norm());
      const auto come_to_rest = [&](DemEngine& engine, double min_time, const std::string& stage) {
        const double start = engine.time();
        const long steps = engine.statistics().steps;
        const bool settled = settle(engine, rest_energy, scene.dem.packing.max_time, 100, min_time);
        result.settle_time += engine.time() - start;
        result.settle_steps += engine.statistics().steps - steps;
        if (!settled)
          throw InputError({file}, "dem.packing.max_time", number_text(scene.dem.packing.max_time),
                           stage + " did not come to rest in that time (kinetic energy " +
                               number_text(engine.translational_kinetic_energy() + engine.rotational_kinetic_energy()) +
                               " J, asked below " + number_text(rest_energy) + " J)",
                           "a longer dem.packing.max_time, or a larger dem.packing.rest_energy");
      };
      if (compact)
        press_with_lid(settling, come_to_rest);
      else
        come_to_rest(*settling, fall_time, what);
      const DemEngine& engine = *settling;
      result.particles = engine.particles();
      result.history = engine.contact_history();
      // The clustered grains' bodies, their members as the engine holds them now (its sorts move
      // them); the structures' are known again by their material.
      result.clusters.clear();
      for (const ClumpState& body : engine.clumps())
        if (result.particles.material[body.members.front()] < static_cast<int>(scene.solids.size()))
          result.clusters.push_back(Clump{body.members, std::nullopt});
      // The springs on the settling box's walls, by the run's wall indices (the run has no wall
      // where its scene opens a whole side, and those springs go).
      std::vector<ContactHistory::WallSpring> kept;
      for (ContactHistory::WallSpring spring : result.history.walls) {
        const PlaneWall& settling_wall = engine.walls().at(static_cast<std::size_t>(spring.wall));
        for (std::size_t w = 0; w < run_walls.size(); ++w)
          if (run_walls[w].axis == settling_wall.axis && run_walls[w].high_side == settling_wall.high_side) {
            spring.wall = static_cast<int>(w);
            kept.push_back(spring);
          }
      }
      result.history.walls = std::move(kept);
    } catch (const std::runtime_error& error) {
      if (dynamic_cast<const InputError*>(&error) != nullptr) throw;
      throw InputError({file}, "dem", "", std::string("the packing's settling cannot run: ") + error.what(), "see the message");
    } catch (const std::invalid_argument& error) {
      throw InputError({file}, "dem", "", std::string("the packing's settling cannot run: ") + error.what(), "see the message");
    }
  };
  settle_in_box(std::move(particles), std::move(clusters), scene.dem.packing.lid, "the inserted bed");

  // The structures on the settled bed: the grains that reach into a structure's box go, the
  // structures' spheres come, and all settle again (the bed takes the structures' weight).
  if (!scene.dem.structures.empty()) {
    const Particles& bed = result.particles;
    Particles spheres;
    for (std::size_t i = 0; i < bed.size(); ++i) {
      const Vector3 x = settings.domain.wrap(bed.position[i]);
      bool clear = true;
      for (const scene::Structure& structure : scene.dem.structures) clear = clear && !reaches_into(structure.box, x, bed.radius[i]);
      if (clear) spheres.add_sphere(x, bed.radius[i], settings.materials.at(static_cast<std::size_t>(bed.material[i])).density, bed.material[i]);
    }
    // The settling gravity is the sand's buoyant one, g (1 - rho_f / rho_s): a structure's spheres
    // settle at the density rho' = (rho - rho_f) / (1 - rho_f / rho_s) that gives them their own
    // buoyant weight in still water under it, and get their own mass back once settled. A
    // structure with water loads (seed 002's, on the mesh's top) has the water's action in them,
    // none at rest (the water's level at the ground): its whole weight, rho' = rho / (1 - rho_f / rho_s).
    std::vector<Clump> clumps;
    std::vector<StructureSpheres> shells;
    for (std::size_t s = 0; s < scene.dem.structures.size(); ++s) {
      shells.push_back(box_shell(scene.dem.structures[s]));
      const StructureSpheres& shell = shells.back();
      const bool out_of_water = !scene.dem.structures[s].upstream_patch.empty();
      const double settling_density = (shell.density - (out_of_water ? 0.0 : scene.fluid.density)) / buoyancy;
      if (!(settling_density > 0.0))
        throw InputError({file}, "dem.structures[" + std::to_string(s) + "].mass", number_text(scene.dem.structures[s].mass),
                         "makes the structure's spheres (" + number_text(shell.density) + " kg/m3) no heavier than the fluid: it would float off the bed",
                         "a mass above the fluid's density times the spheres' volume, " +
                             number_text(scene.fluid.density * static_cast<double>(shell.centres.size()) * 4.0 / 3.0 * M_PI * std::pow(shell.radius, 3)) + " kg");
      Clump clump;
      for (const Vector3& centre : shell.centres)
        clump.members.push_back(spheres.add_sphere(centre, shell.radius, settling_density, structure_material(scene, s)));
      clumps.push_back(std::move(clump));
    }
    settle_in_box(std::move(spheres), std::move(clumps), false, "the bed with its structures");
    Particles& settled = result.particles;
    for (std::size_t i = 0; i < settled.size(); ++i) {
      const int material = settled.material[i];
      if (material < static_cast<int>(scene.solids.size())) continue;
      const double r = settled.radius[i];
      settled.mass[i] = shells.at(static_cast<std::size_t>(material) - scene.solids.size()).density * 4.0 / 3.0 * M_PI * r * r * r;
      settled.inertia[i] = 0.4 * settled.mass[i] * r * r;
    }
  }
  Particles& p = result.particles;
  double highest = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.position[i] = settings.domain.wrap(p.position[i]);
    p.velocity[i].setZero();
    p.angular_velocity[i].setZero();
    p.force[i].setZero();
    p.torque[i].setZero();
    highest = std::max(highest, p.position[i].z() + p.radius[i]);
  }
  if (highest > domain_top)
    throw InputError({file}, "initial.regions", "", "the settled bed reaches z = " + number_text(highest) +
                         " m, above the DEM's top at " + number_text(domain_top) + " m (the domain's, and dem.headroom above it)",
                     "a taller domain, or less solids in the regions");
  result.settle_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace

std::string packing_provenance(const scene::Scene& scene) {
  std::string text;
  const auto item = [&](const std::string& key, std::initializer_list<double> values) {
    text += key + "=";
    bool first = true;
    for (double v : values) {
      text += (first ? "" : ",") + formatted("%.17g", v);
      first = false;
    }
    text += ";";
  };
  const scene::Domain& d = scene.domain;
  item("origin", {d.origin[0], d.origin[1], d.origin[2]});
  item("length", {d.length[0], d.length[1], d.length[2]});
  item("periodic", {double(d.periodic[0]), double(d.periodic[1]), double(d.periodic[2])});
  item("gravity", {d.gravity[0], d.gravity[1], d.gravity[2]});
  item("fluid_density", {scene.fluid.density});
  text += "contact=" + scene.closures.contact.model + ";rolling=" + scene.closures.rolling_resistance.model + ";";
  const auto material = [&](const std::string& key, const scene::DemMaterial& m) {
    item(key, {m.youngs_modulus, m.poisson_ratio, m.normal_stiffness, m.tangential_stiffness, m.friction_coefficient, m.rolling_friction});
  };
  for (const scene::SolidPhase& phase : scene.solids) {
    item("solid", {phase.diameter, phase.density, phase.restitution});
    if (phase.size_distribution) {
      text += "sieves=";
      for (double v : phase.size_distribution->sieve_diameters) text += formatted("%.17g", v) + ",";
      text += ";fractions=";
      for (double v : phase.size_distribution->mass_fractions) text += formatted("%.17g", v) + ",";
      text += ";";
    }
    material("material", phase.dem);
  }
  material("wall", scene.dem.wall);
  for (const scene::InitialRegion& r : scene.initial.regions) {
    item("region_min", {r.box.min[0], r.box.min[1], r.box.min[2]});
    item("region_max", {r.box.max[0], r.box.max[1], r.box.max[2]});
    text += "eps_s=";
    for (double v : r.eps_s) text += formatted("%.17g", v) + ",";
    text += ";";
  }
  for (const scene::Structure& st : scene.dem.structures) {
    item("structure_min", {st.box.min[0], st.box.min[1], st.box.min[2]});
    item("structure_max", {st.box.max[0], st.box.max[1], st.box.max[2]});
    item("structure", {st.sphere_diameter, st.base_spacing, st.wall_spacing, st.mass, st.upstream_patch.empty() ? 0.0 : 1.0});
  }
  const scene::DemPacking& pk = scene.dem.packing;
  item("packing", {static_cast<double>(pk.seed), pk.insertion_fraction, pk.friction, pk.rest_energy, pk.max_time});
  if (pk.lid) item("lid", {pk.lid_speed});
  item("dem", {scene.dem.time_step_safety, scene.dem.skin});
  if (scene.dem.time_step > 0.0) item("dem_time_step", {scene.dem.time_step});
  if (scene.dem.clusters_from > 0.0) item("clusters_from", {scene.dem.clusters_from});
  if (scene.dem.headroom > 0.0) item("headroom", {scene.dem.headroom});
  return text;
}

std::vector<Clump> structure_clumps(const scene::Scene& scene, const Particles& particles) {
  std::vector<Clump> clumps(scene.dem.structures.size());
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const int s = particles.material[i] - static_cast<int>(scene.solids.size());
    if (s >= 0 && static_cast<std::size_t>(s) < clumps.size()) clumps[static_cast<std::size_t>(s)].members.push_back(i);
  }
  for (std::size_t s = 0; s < clumps.size(); ++s)
    if (clumps[s].members.empty())
      throw std::invalid_argument("structure \"" + scene.dem.structures[s].name + "\" has no sphere among the particles");
  return clumps;
}

ScenePacking scene_packing(const scene::Scene& scene, const std::filesystem::path& file) {
  if (scene.solids.size() != 1)
    throw InputError({scene.file.string()}, "solids", std::to_string(scene.solids.size()) + " phases",
                     "a CFD-DEM run deposits its particles as one solid phase", "one [[solids]] entry (with its size distribution)");
  const scene::Vector& g = scene.domain.gravity;
  if (!(g[0] == 0.0 && g[1] == 0.0 && g[2] < 0.0))
    throw InputError({scene.file.string()}, "domain.gravity", "", "a CFD-DEM packing settles along -z", "gravity [0, 0, -g]");
  std::error_code error;
  if (std::filesystem::exists(file, error)) {
    ScenePacking result;
    PackingFile read;
    try {
      read = read_packing_file(file);
    } catch (const std::runtime_error& e) {
      throw InputError({scene.file.string()}, "dem.packing.file", "\"" + file.string() + "\"", e.what(), "a packing file quicksand wrote");
    }
    const std::string expected = packing_provenance(scene);
    if (read.made_from != expected) {
      // The first item that differs, to say what changed.
      std::size_t at = 0;
      while (at < expected.size() && at < read.made_from.size() && expected[at] == read.made_from[at]) ++at;
      const std::size_t item_start = expected.rfind(';', at == 0 ? 0 : at - 1);
      const std::size_t begin = item_start == std::string::npos ? 0 : item_start + 1;
      const std::string item = expected.substr(begin, expected.find(';', begin) - begin);
      throw InputError({scene.file.string()}, "dem.packing.file", "\"" + file.string() + "\"",
                       "the packing was made from another scene (this scene's " +
                           (read.made_from.empty() ? std::string("file names none") : "\"" + item.substr(0, item.find('=')) + "\" differs") +
                           ")",
                       "delete the file to make the packing again, or name another file in dem.packing.file");
    }
    result.particles = std::move(read.particles);
    result.history = std::move(read.history);
    result.clusters = std::move(read.clumps);
    result.loaded = true;
    if (result.clusters.empty() != (scene.dem.clusters_from <= 0.0))
      throw InputError({scene.file.string()}, "dem.packing.file", "\"" + file.string() + "\"",
                       result.clusters.empty() ? "the packing holds no clusters, and the scene asks for them (dem.clusters_from)"
                                               : "the packing holds clusters, and the scene asks for none",
                       "the packing of this scene (delete the file to make it again)");
    const Particles& p = result.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      bool inside = p.material[i] >= 0 && p.material[i] < structure_material(scene, scene.dem.structures.size());
      for (int a = 0; a < 3; ++a) {
        const double low = scene.domain.origin[static_cast<std::size_t>(a)],
                     high = low + scene.domain.length[static_cast<std::size_t>(a)] + (a == 2 ? scene.dem.headroom : 0.0);
        inside = inside && p.position[i][a] >= low && p.position[i][a] <= high;
      }
      if (!inside)
        throw InputError({scene.file.string()}, "dem.packing.file", "\"" + file.string() + "\"",
                         "sphere " + std::to_string(p.id[i]) + " lies outside this scene's domain or names another material",
                         "the packing of this scene (delete the file to make it again)");
    }
    return result;
  }
  ScenePacking result = make_packing(scene);
  std::filesystem::create_directories(file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path(), error);
  try {
    save_packing(file, result.particles, result.history, packing_provenance(scene), result.clusters);
  } catch (const std::runtime_error& e) {
    throw InputError({scene.file.string()}, "dem.packing.file", "\"" + file.string() + "\"", e.what(), "a path this user may write");
  }
  return result;
}

}  // namespace quicksand::dem
