#include "quicksand/fluid/initial_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>

#include "quicksand/closures/registry.hpp"

namespace quicksand {
namespace {

std::string format(double value) {
  std::ostringstream text;
  text.precision(10);
  text << value;
  return text.str();
}

std::string format(const scene::Vector& v, int dimension) {
  std::string text = "(";
  for (int a = 0; a < dimension; ++a) text += (a ? ", " : "") + format(v[static_cast<std::size_t>(a)]);
  return text + ")";
}

std::vector<double> centres(const std::vector<double>& nodes) {
  std::vector<double> c(nodes.size() - 1);
  // The centre lies midway between its faces, also on a graded axis.
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = 0.5 * (nodes[i] + nodes[i + 1]);
  return c;
}

// The one axis gravity acts along; -1 without gravity.
int gravity_axis(const scene::Domain& domain) {
  int axis = -1;
  for (int a = 0; a < domain.dimension; ++a) {
    if (domain.gravity[static_cast<std::size_t>(a)] == 0.0) continue;
    if (axis >= 0)
      throw std::invalid_argument("initial state: gravity " + format(domain.gravity, domain.dimension) +
                                  " m/s2 has components on two axes; the hydrostatic pressure and the bed's columns "
                                  "need gravity along one axis of the mesh");
    axis = a;
  }
  return axis;
}

// Where along gravity the pressure reference lies, and the hydrostatic and excess pressures there.
struct PressureReference {
  double coordinate = 0;   // along the gravity axis [m]
  double hydrostatic = 0;  // [Pa]
  double excess = 0;       // p - hydrostatic, the same everywhere at rest [Pa]
};

PressureReference pressure_reference(const scene::Scene& scene, int axis) {
  PressureReference ref;
  const auto outflow = std::find_if(scene.patches.begin(), scene.patches.end(),
                                    [](const scene::Patch& p) { return p.type == scene::PatchType::pressure_outflow; });
  if (axis < 0) {
    // Without gravity the pressure is uniform: only its level matters.
    if (outflow != scene.patches.end()) {
      const bool excess = outflow->pressure_reference == scene::PressureReference::excess;
      ref.hydrostatic = excess ? 0.0 : outflow->pressure;
      ref.excess = excess ? outflow->pressure : 0.0;
    }
    return ref;
  }
  const auto& nodes = scene.mesh.axes[static_cast<std::size_t>(axis)].nodes;
  if (outflow == scene.patches.end()) {
    // The top is the side gravity points away from.
    ref.coordinate = scene.domain.gravity[static_cast<std::size_t>(axis)] < 0.0 ? nodes.back() : nodes.front();
    return ref;
  }
  if (outflow->axis == axis) {
    ref.coordinate = outflow->high_side ? nodes.back() : nodes.front();
  } else {
    // A patch on a side parallel to gravity: its extent along the other axes (x, y, z minus the
    // patch's own) is range_a then range_b; take the middle of the one along gravity.
    const int slot = axis < outflow->axis ? axis : axis - 1;
    const auto& range = slot == 0 ? outflow->range_a : outflow->range_b;
    ref.coordinate = 0.5 * (range[0] + range[1]);
  }
  const bool excess = outflow->pressure_reference == scene::PressureReference::excess;
  ref.hydrostatic = excess ? 0.0 : outflow->pressure;
  ref.excess = excess ? outflow->pressure : 0.0;
  return ref;
}

bool inside(const scene::Box& box, const std::array<double, 3>& x, int dimension) {
  for (int a = 0; a < dimension; ++a) {
    const auto s = static_cast<std::size_t>(a);
    if (x[s] < box.min[s] || x[s] > box.max[s]) return false;
  }
  return true;
}

// What a region's fill means for the balance: its total, its composition and its buoyancy.
struct RegionBed {
  double solids = 0;               // sum of the region's eps_s [-]
  std::vector<double> share;       // each phase's share of the solids volume [-]
  double buoyant_density = 0;      // sum_m share_m (rho_m - rho_f) [kg/m3]
  double eps_star = 0;             // fluid fraction at the packing limit of this composition [-]
};

std::vector<RegionBed> region_beds(const scene::Scene& scene) {
  const std::size_t phases = scene.solids.size();
  std::vector<RegionBed> beds;
  std::unique_ptr<const closures::PackingModel> packing;
  std::vector<double> diameters, mono;
  for (const auto& s : scene.solids) {
    diameters.push_back(s.diameter);
    mono.push_back(s.max_packing);
  }
  for (const auto& region : scene.initial.regions) {
    if (region.eps_s.size() != phases)
      throw std::invalid_argument("initial state: region \"" + region.name + "\" gives " + std::to_string(region.eps_s.size()) +
                                  " solids fractions for " + std::to_string(phases) + " solid phases");
    RegionBed bed;
    bed.solids = std::accumulate(region.eps_s.begin(), region.eps_s.end(), 0.0);
    bed.eps_star = scene.closures.eps_star;
    if (bed.solids > 0.0) {
      for (std::size_t m = 0; m < phases; ++m) {
        bed.share.push_back(region.eps_s[m] / bed.solids);
        // The mixture's buoyant density per unit solids volume: sum_m share_m (rho_m - rho_f).
        bed.buoyant_density += bed.share.back() * (scene.solids[m].density - scene.fluid.density);
      }
      if (scene.closures.packing.model != "constant") {
        // The composition does not change under compression, so neither does its packing limit.
        if (!packing) packing = closures::make_packing(scene.closures.packing.model, scene.closures.packing.parameters);
        bed.eps_star = 1.0 - packing->max_solids_fraction(diameters, region.eps_s, mono);
      }
    } else {
      bed.share.assign(phases, 0.0);
    }
    beds.push_back(std::move(bed));
  }
  return beds;
}

// The solids fraction s of one cell of an equilibrium bed, with the load `load_top` [Pa] on its
// top face and `half_weight` = (buoyant density) |g| h / 2 [Pa], the weight of its upper half per
// unit solids fraction: the Schaeffer pressure at the centre carries both,
//   A (s - s_star)^n = load_top + s half_weight,   s_star = 1 - eps_star,  s > s_star.
// With x = s - s_star the fixed point x <- ((load_top + (s_star + x) half_weight) / A)^(1/n) rises
// monotonically from below to the root, contracting by half_weight x / (n A x^n) <= 1/n there
// (since A x^n >= x half_weight), so it reaches round-off in a few passes.
double balanced_solids_fraction(double load_top, double half_weight, double eps_star, double A, double n) {
  const double s_star = 1.0 - eps_star;
  double x = 0.0;
  for (int pass = 0; pass < 1000; ++pass) {
    // x = ((load_top + (s_star + x) half_weight) / A)^(1/n)
    const double next = std::pow((load_top + (s_star + x) * half_weight) / A, 1.0 / n);
    if (!(next > x)) break;  // no more rise: converged to round-off
    x = next;
  }
  const double s = s_star + x;
  if (!(s < 1.0))
    throw std::invalid_argument("initial state: the Schaeffer pressure (A = " + format(A) + " Pa, n = " + format(n) +
                                ") cannot carry a load of " + format(load_top) + " Pa below any solids fraction under 1");
  return s;
}

}  // namespace

InitialState initial_state(const scene::Scene& scene) {
  const int dimension = scene.domain.dimension;
  const std::size_t phases = scene.solids.size();
  const int axis = gravity_axis(scene.domain);

  InitialState state;
  std::array<std::vector<double>, 3> centre;
  for (std::size_t a = 0; a < 3; ++a) {
    const auto& nodes = scene.mesh.axes[a].nodes;
    if (nodes.size() < 2) throw std::invalid_argument("initial state: mesh axis " + std::to_string(a) + " has no cell");
    centre[a] = centres(nodes);
    state.cells[a] = static_cast<int>(centre[a].size());
  }
  const std::size_t cells = static_cast<std::size_t>(state.cells[0]) * static_cast<std::size_t>(state.cells[1]) *
                            static_cast<std::size_t>(state.cells[2]);
  auto width = [&](std::size_t a, int i) {
    const auto& nodes = scene.mesh.axes[a].nodes;
    return nodes[static_cast<std::size_t>(i) + 1] - nodes[static_cast<std::size_t>(i)];
  };

  // ---- fractions as filled: the last region holding the centre wins
  const std::vector<RegionBed> beds = region_beds(scene);
  std::vector<int> region_of(cells, -1);
  for (int k = 0; k < state.cells[2]; ++k)
    for (int j = 0; j < state.cells[1]; ++j)
      for (int i = 0; i < state.cells[0]; ++i) {
        const std::array<double, 3> x{centre[0][static_cast<std::size_t>(i)], centre[1][static_cast<std::size_t>(j)],
                                      centre[2][static_cast<std::size_t>(k)]};
        for (std::size_t r = scene.initial.regions.size(); r-- > 0;)
          if (inside(scene.initial.regions[r].box, x, dimension)) {
            region_of[state.index(i, j, k)] = static_cast<int>(r);
            break;
          }
      }
  // The transported granular temperature's start, where a region gives one.
  state.theta.assign(scene.solids.size(), std::vector<double>(cells, 0.0));
  for (std::size_t c = 0; c < cells; ++c)
    if (region_of[c] >= 0)
      if (const auto& theta = scene.initial.regions[static_cast<std::size_t>(region_of[c])].theta; !theta.empty())
        for (std::size_t m = 0; m < theta.size(); ++m) state.theta[m][c] = theta[m];
  // Total solids fraction per cell; the phases follow it in their region's shares.
  std::vector<double> solids(cells, 0.0);
  for (std::size_t c = 0; c < cells; ++c)
    if (region_of[c] >= 0) solids[c] = beds[static_cast<std::size_t>(region_of[c])].solids;

  // ---- the equilibrium bed
  const std::string& friction = scene.closures.friction.model;
  const bool any_solids = std::any_of(solids.begin(), solids.end(), [](double s) { return s > 0.0; });
  const bool compress = scene.initial.bed_state == scene::BedState::equilibrium && friction != "none" && any_solids && axis >= 0;
  if (compress) {
    if (friction != "schaeffer")
      throw std::invalid_argument("initial state: bed_state = \"equilibrium\" balances the bed with the Schaeffer pressure; "
                                  "friction = \"" + friction + "\" has no such balance here. Allowed: friction = \"schaeffer\", "
                                  "or bed_state = \"as-filled\"");
    if (scene.domain.periodic[static_cast<std::size_t>(axis)])
      throw std::invalid_argument("initial state: gravity acts along a periodic axis, so a bed has no top to load it from; "
                                  "use bed_state = \"as-filled\"");
    for (std::size_t r = 0; r < beds.size(); ++r)
      if (beds[r].solids > 0.0 && beds[r].buoyant_density < 0.0)
        throw std::invalid_argument("initial state: the solids of region \"" + scene.initial.regions[r].name +
                                    "\" are lighter than the fluid (buoyant density " + format(beds[r].buoyant_density) +
                                    " kg/m3) and would float, not rest on a bed; use bed_state = \"as-filled\"");
    const closures::ParameterValues law =
        closures::resolve_parameters(closures::closure(closures::Family::friction, friction), scene.closures.friction.parameters);
    const double A = law.at("A");
    const double n = law.at("n");
    const double g = std::abs(scene.domain.gravity[static_cast<std::size_t>(axis)]);
    const bool downward = scene.domain.gravity[static_cast<std::size_t>(axis)] < 0.0;  // the top is the high side
    const int along = state.cells[static_cast<std::size_t>(axis)];
    // The two axes across gravity number the columns.
    const std::size_t across_a = axis == 0 ? 1 : 0;
    const std::size_t across_b = axis == 2 ? 1 : 2;
    for (int b = 0; b < state.cells[across_b]; ++b)
      for (int a = 0; a < state.cells[across_a]; ++a) {
        double load = 0.0;  // on the top face of the next cell down [Pa]
        for (int step = 0; step < along; ++step) {
          const int l = downward ? along - 1 - step : step;
          std::array<int, 3> ijk{};
          ijk[static_cast<std::size_t>(axis)] = l;
          ijk[across_a] = a;
          ijk[across_b] = b;
          const std::size_t c = state.index(ijk[0], ijk[1], ijk[2]);
          if (solids[c] <= 0.0) {
            load = 0.0;  // clear fluid carries no load: the next bed down starts afresh
            continue;
          }
          const RegionBed& bed = beds[static_cast<std::size_t>(region_of[c])];
          // The buoyant weight of the cell's upper half per unit solids fraction: (rho_s - rho_f) |g| h / 2.
          const double half_weight = bed.buoyant_density * g * 0.5 * width(static_cast<std::size_t>(axis), l);
          // The balance sets the fraction whatever the fill: a looser fill is compressed, a denser
          // one relaxed, since a fill denser than the balance would carry a uniform p_s that no
          // weight holds up and the bed would start by expanding.
          if (load + solids[c] * half_weight > 0.0) solids[c] = balanced_solids_fraction(load, half_weight, bed.eps_star, A, n);
          // The load on the bottom face adds both halves of the cell: + s (rho_s - rho_f) |g| h.
          load += 2.0 * solids[c] * half_weight;
        }
      }
  }

  // ---- fractions, pressures, mass
  state.eps_s.assign(phases, std::vector<double>(cells, 0.0));
  state.eps_f.assign(cells, 1.0);
  state.p_s.assign(cells, 0.0);
  state.pressure.assign(cells, 0.0);
  state.hydrostatic_pressure.assign(cells, 0.0);
  std::unique_ptr<const closures::FrictionLaw> law;
  if (friction != "none" && phases > 0) law = closures::make_friction(friction, scene.closures.friction.parameters);
  const double phi = phases > 0 ? scene.solids.front().friction_angle : 0.0;  // p_s does not depend on it
  const PressureReference ref = pressure_reference(scene, axis);
  double mass_filled = 0.0, mass = 0.0;
  for (int k = 0; k < state.cells[2]; ++k)
    for (int j = 0; j < state.cells[1]; ++j)
      for (int i = 0; i < state.cells[0]; ++i) {
        const std::size_t c = state.index(i, j, k);
        const double volume = width(0, i) * width(1, j) * width(2, k);
        if (region_of[c] >= 0) {
          const auto r = static_cast<std::size_t>(region_of[c]);
          const RegionBed& bed = beds[r];
          double sum = 0.0;
          for (std::size_t m = 0; m < phases; ++m) {
            // Every phase keeps its share of the (compressed) total; an unchanged fill keeps its own numbers.
            state.eps_s[m][c] = solids[c] == bed.solids ? scene.initial.regions[r].eps_s[m] : bed.share[m] * solids[c];
            sum += state.eps_s[m][c];
            mass_filled += scene.solids[m].density * scene.initial.regions[r].eps_s[m] * volume;
            mass += scene.solids[m].density * state.eps_s[m][c] * volume;
          }
          // eps_f = 1 - sum_m eps_s,m
          state.eps_f[c] = 1.0 - sum;
          if (law && sum > 0.0) state.p_s[c] = law->stress({state.eps_f[c], bed.eps_star, phi, 0.0}).p_s;
        }
        if (axis >= 0) {
          const std::array<int, 3> ijk{i, j, k};
          const auto s = static_cast<std::size_t>(axis);
          // p_hydrostatic(x) = p_ref + rho_f g . (x - x_ref), gravity along one axis: exact at the centre.
          state.hydrostatic_pressure[c] = ref.hydrostatic + scene.fluid.density * scene.domain.gravity[s] *
                                                                (centre[s][static_cast<std::size_t>(ijk[s])] - ref.coordinate);
        } else {
          state.hydrostatic_pressure[c] = ref.hydrostatic;
        }
        // At rest the fluid carries the reference's excess everywhere: p = p_hydrostatic + p_excess.
        state.pressure[c] = state.hydrostatic_pressure[c] + ref.excess;
      }
  // (m - m_filled) / m_filled
  state.mass_change = mass_filled > 0.0 ? (mass - mass_filled) / mass_filled : 0.0;
  return state;
}

double pressure_datum(const scene::Scene& scene, const scene::Patch& patch) {
  const int axis = gravity_axis(scene.domain);
  const double rho_f = scene.fluid.density;
  if (patch.pressure_reference == scene::PressureReference::excess) {
    // p = p_hydrostatic(x) + excess, p_hydrostatic(x) = ref.hydrostatic + rho_f g (x - x_ref) along gravity
    const PressureReference ref = pressure_reference(scene, axis);
    const double at_reference = axis < 0 ? 0.0 : rho_f * scene.domain.gravity[static_cast<std::size_t>(axis)] * ref.coordinate;
    return patch.pressure + ref.hydrostatic - at_reference;
  }
  // Gauge: the given pressure holds on the patch's side, at the middle of the patch.
  std::array<double, 3> middle{};
  int slot = 0;
  for (int a = 0; a < scene.domain.dimension; ++a) {
    const auto& nodes = scene.mesh.axes[static_cast<std::size_t>(a)].nodes;
    if (a == patch.axis) {
      middle[static_cast<std::size_t>(a)] = patch.high_side ? nodes.back() : nodes.front();
      continue;
    }
    const auto& range = slot++ == 0 ? patch.range_a : patch.range_b;
    middle[static_cast<std::size_t>(a)] = 0.5 * (range[0] + range[1]);
  }
  double hydrostatic = 0;
  for (int a = 0; a < scene.domain.dimension; ++a)
    hydrostatic += rho_f * scene.domain.gravity[static_cast<std::size_t>(a)] * middle[static_cast<std::size_t>(a)];
  return patch.pressure - hydrostatic;
}

}  // namespace quicksand
