// Scene file -> Scene: strict, every default filled and documented here, every error pointing
// into the file. The order of reading follows the order of an example scene: domain -> mesh ->
// materials -> closures -> initial state -> boundaries -> time -> numerics -> output -> DEM.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>

#include "quicksand/closures/registry.hpp"
#include "quicksand/format.hpp"
#include "quicksand/nearest_name.hpp"
#include "quicksand/scene/scene.hpp"
#include "table_reader.hpp"

namespace quicksand::scene {
namespace {

constexpr double pi = 3.14159265358979323846;
const char* const axis_names[3] = {"x", "y", "z"};

std::string value_list(const std::vector<double>& values) {
  std::string text = "[";
  for (std::size_t i = 0; i < values.size(); ++i) text += (i ? ", " : "") + format_number(values[i]);
  return text + "]";
}

// ------------------------------------------------------------------ mesh
std::vector<double> zone_widths(const MeshZone& zone) {
  // Geometric widths w_i = w_0 q^i with q = grading^(1/(n-1)), summing to the zone's length.
  std::vector<double> widths(static_cast<std::size_t>(zone.cells));
  const double q = zone.cells > 1 ? std::pow(zone.grading, 1.0 / (zone.cells - 1)) : 1.0;
  double sum = 0.0, w = 1.0;
  for (auto& width : widths) {
    width = w;
    sum += w;
    w *= q;
  }
  for (auto& width : widths) width *= zone.length / sum;
  return widths;
}

AxisMesh read_axis(TableReader& mesh, int axis, double origin, double length, std::optional<long> uniform_cells) {
  AxisMesh result;
  const std::string name = axis_names[axis];
  if (auto table = mesh.table_if(name)) {
    if (uniform_cells) table->fail("zones", "", "axis " + name + " is given both by mesh.cells and by [mesh." + name + "]", "one of the two");
    auto zones = table->tables("zones");
    if (zones.empty()) table->fail("zones", "", "missing required key", "an array of { length, cells, grading } zones");
    for (auto& zone : zones) {
      MeshZone z;
      z.length = zone.number("length", positive("m"));
      z.cells = static_cast<int>(zone.integer("cells", 1, 100000));
      z.grading = zone.number_or("grading", 1.0, positive("-, last cell width over first"));
      // A grading so extreme that a cell's width vanishes next to the zone's (or overflows) leaves
      // no spacing to divide by.
      const std::vector<double> widths = zone_widths(z);
      const auto [narrowest, widest] = std::minmax_element(widths.begin(), widths.end());
      if (!std::isfinite(*narrowest) || !std::isfinite(*widest) || !(*narrowest > 1e-9 * z.length))
        zone.fail("grading", format_number(z.grading), "so extreme that the zone's narrowest cell is below a billionth of its length",
                  "a grading whose cells are at least 1e-9 of the zone's length (about 1e-9 to 1e9 with few cells)");
      zone.finish();
      result.zones.push_back(z);
    }
    table->finish();
    const double total = std::accumulate(result.zones.begin(), result.zones.end(), 0.0,
                                         [](double sum, const MeshZone& z) { return sum + z.length; });
    if (std::abs(total - length) > 1e-9 * length)
      table->fail("zones", "lengths summing to " + format_number(total), "the zones do not span the domain",
                  "zone lengths summing to domain.length[" + std::to_string(axis) + "] = " + format_number(length));
  } else {
    if (!uniform_cells) mesh.fail("cells", "", "missing required key", "mesh.cells = [n per axis] or a [mesh." + name + "] table of zones");
    result.zones.push_back({length, static_cast<int>(*uniform_cells), 1.0});
  }
  result.nodes.push_back(origin);
  for (const auto& zone : result.zones)
    for (double width : zone_widths(zone)) result.nodes.push_back(result.nodes.back() + width);
  result.nodes.back() = origin + length;  // no round-off gap at the far side
  return result;
}

// ------------------------------------------------------------------ closures
ClosureChoice read_closure(TableReader& closures, std::string_view key, closures::Family family, std::string fallback,
                           bool may_be_none) {
  ClosureChoice choice;
  std::vector<std::string> allowed;
  for (auto name : closures::closure_names(family)) allowed.emplace_back(name);
  if (family == closures::Family::drag) {  // fluid-solid and solid-solid laws answer different keys
    const bool solid_solid = key == "solids_drag";
    std::erase_if(allowed, [&](const std::string& name) {
      return std::holds_alternative<closures::SolidSolidDragFactory>(closures::find_closure(family, name)->factory) != solid_solid;
    });
  }
  if (family == closures::Family::contact) {  // the sliding and rolling laws are not whole contact laws
    std::erase(allowed, "coulomb");
    std::erase(allowed, "constant-directional-torque");
    if (key == "rolling_resistance") allowed = {"constant-directional-torque"};
  }
  if (may_be_none) allowed.push_back("none");
  const toml::node* value = closures.node(key);
  std::optional<TableReader> table;
  if (value == nullptr) {
    choice.model = fallback;
  } else if (value->is_string()) {
    choice.model = closures.choice_or(key, fallback, allowed);
  } else {
    table = closures.table(key);
    choice.model = table->choice("model", allowed);
  }
  const closures::Closure* row = choice.model == "none" ? nullptr : closures::find_closure(family, choice.model);
  if (table) {
    closures::ParameterValues given;
    if (row != nullptr)
      for (const auto& parameter : row->parameters)
        if (table->has(parameter.name)) given[std::string(parameter.name)] = table->number(parameter.name, any_number(parameter.unit));
    table->finish();  // an unknown parameter fails here with the nearest valid name
    try {
      if (row != nullptr) choice.parameters = closures::resolve_parameters(*row, given);
    } catch (const closures::ArgumentError& error) {
      table->fail(error.key, error.value, error.problem, error.allowed);
    }
  } else if (row != nullptr) {
    choice.parameters = closures::resolve_parameters(*row, {});
  }
  return choice;
}

// ------------------------------------------------------------------ materials
// A DEM material from its table; a key the table leaves out takes its value in `defaults` (the
// wall's: the first solid's material, so that [dem.wall] need name only what differs).
DemMaterial read_dem_material(std::optional<TableReader> table, const DemMaterial& defaults = DemMaterial{}) {
  DemMaterial m = defaults;
  if (!table) return m;
  m.youngs_modulus = table->number_or("youngs_modulus", defaults.youngs_modulus, positive("Pa"));
  m.poisson_ratio = table->number_or("poisson_ratio", defaults.poisson_ratio, Range{-1.0, 0.5, true, true, "-"});
  m.normal_stiffness = table->number_or("normal_stiffness", defaults.normal_stiffness, positive("N/m"));
  // The tangential stiffness follows the normal one given beside it (as for a particle's own material).
  m.tangential_stiffness = table->number_or(
      "tangential_stiffness", table->has("normal_stiffness") ? m.normal_stiffness : defaults.tangential_stiffness, positive("N/m"));
  m.friction_coefficient = table->number_or("friction_coefficient", defaults.friction_coefficient, non_negative("-"));
  m.rolling_friction = table->number_or("rolling_friction", defaults.rolling_friction, non_negative("-"));
  table->finish();
  return m;
}

// Densities and gravity beyond any material's or any centrifuge's: a typing slip, and numbers whose
// products (a bed's weight, its Schaeffer pressure) overflow.
constexpr double densest = 1e5;             // kg/m3; osmium, the densest element, is 22,590
constexpr double strongest_gravity = 1e5;   // m/s2; 10,000 g, beyond geotechnical centrifuges

void check_density(TableReader& t, double density) {
  if (density > densest)
    t.fail("density", format_number(density), "denser than any solid or liquid (osmium: 22,590 kg/m3)",
           "a density of at most " + format_number(densest) + " kg/m3");
}

SolidPhase read_solid(TableReader& t, std::size_t index) {
  SolidPhase s;
  s.name = t.text_or("name", "s" + std::to_string(index + 1));
  s.diameter = t.number("diameter", Range{0.0, 1.0, true, false, "m"});
  s.density = t.number("density", positive("kg/m3"));
  check_density(t, s.density);
  s.restitution = t.number("restitution", fraction_closed());
  s.friction_angle = t.number("friction_angle", Range{0.0, 90.0, false, true, "deg"}) * pi / 180.0;
  s.max_packing = t.number_or("max_packing", 0.63, fraction_open());
  if (auto psd = t.table_if("size_distribution")) {
    SizeDistribution d;
    d.sieve_diameters = psd->numbers("sieve_diameters", 0, positive("m"));
    d.mass_fractions = psd->numbers("mass_fractions", 0, fraction_closed());
    if (d.sieve_diameters.size() != d.mass_fractions.size() + 1)
      psd->fail("sieve_diameters", value_list(d.sieve_diameters), "needs one more sieve than classes",
                std::to_string(d.mass_fractions.size() + 1) + " sieve diameters for " + std::to_string(d.mass_fractions.size()) + " mass fractions");
    if (!std::is_sorted(d.sieve_diameters.begin(), d.sieve_diameters.end()) ||
        std::adjacent_find(d.sieve_diameters.begin(), d.sieve_diameters.end()) != d.sieve_diameters.end())
      psd->fail("sieve_diameters", value_list(d.sieve_diameters), "not strictly increasing", "sieve diameters in increasing order");
    const double sum = std::accumulate(d.mass_fractions.begin(), d.mass_fractions.end(), 0.0);
    if (std::abs(sum - 1.0) > 1e-6) psd->fail("mass_fractions", value_list(d.mass_fractions), "sum to " + format_number(sum), "fractions summing to 1");
    psd->finish();
    s.size_distribution = d;
  }
  s.dem = read_dem_material(t.table_if("dem"));
  t.finish();
  return s;
}

// ------------------------------------------------------------------ geometry helpers
Vector read_point(TableReader& t, std::string_view key, const Domain& domain, bool required) {
  Vector p{0, 0, 0};
  const auto values = required ? std::optional(t.numbers(key, static_cast<std::size_t>(domain.dimension), any_number("m")))
                               : t.numbers_if(key, static_cast<std::size_t>(domain.dimension), any_number("m"));
  if (!values) return p;
  for (int a = 0; a < domain.dimension; ++a) {
    const double lo = domain.origin[a], hi = domain.origin[a] + domain.length[a];
    const double tol = 1e-12 * domain.length[a];
    if ((*values)[a] < lo - tol || (*values)[a] > hi + tol)
      t.fail(key, value_list(*values), std::string("outside the domain along ") + axis_names[a],
             "points with " + std::string(axis_names[a]) + " in [" + format_number(lo) + ", " + format_number(hi) + "]");
    p[a] = (*values)[a];
  }
  return p;
}

Walls read_walls(std::optional<TableReader> t, Walls fallback) {
  if (!t) return fallback;
  const std::vector<std::string> slips{"no-slip", "free-slip"};
  Walls w;
  w.fluid = t->choice_or("fluid", fallback.fluid == Slip::no_slip ? "no-slip" : "free-slip", slips) == "no-slip" ? Slip::no_slip : Slip::free_slip;
  w.solids = t->choice_or("solids", fallback.solids == Slip::no_slip ? "no-slip" : "free-slip", slips) == "no-slip" ? Slip::no_slip : Slip::free_slip;
  t->finish();
  return w;
}

std::vector<double> read_fractions(TableReader& t, std::string_view key, std::size_t phases, bool required) {
  if (phases == 0) {
    if (t.has(key)) t.fail(key, "", "the scene has no solid phases", "no " + std::string(key) + " key");
    return {};
  }
  auto values = required ? std::optional(t.numbers(key, phases, fraction_closed())) : t.numbers_if(key, phases, fraction_closed());
  if (!values) return std::vector<double>(phases, 0.0);
  const double sum = std::accumulate(values->begin(), values->end(), 0.0);
  if (sum >= 1.0) t.fail(key, value_list(*values), "solids fill the whole volume (sum " + format_number(sum) + ")", "solids fractions summing to less than 1");
  return *values;
}

// A patch covers whole faces: each end of its range must be a face of the mesh (to a millionth of
// the cells' width there), or the faces it opens would not be what it says.
void check_on_faces(TableReader& t, const std::string& key, const std::vector<double>& values, const AxisMesh& axis) {
  const auto& nodes = axis.nodes;
  for (const double end : values) {
    const auto above = std::lower_bound(nodes.begin(), nodes.end(), end);
    const double upper = above == nodes.end() ? nodes.back() : *above;
    const double lower = above == nodes.begin() ? nodes.front() : *(above - 1);
    const double width = std::max(upper - lower, 0.0);
    const double tolerance = 1e-6 * (width > 0.0 ? width : nodes.back() - nodes.front());
    if (std::abs(end - lower) <= tolerance || std::abs(end - upper) <= tolerance) continue;
    t.fail(key, value_list(values),
           "the end " + format_number(end) + " m falls between the mesh faces at " + format_number(lower) + " and " +
               format_number(upper) + " m, and the patch would open the faces whose centres it covers, not what it says",
           "ends on mesh faces; or mesh zones that put a face at each end");
  }
}

Patch read_patch(TableReader& t, const Domain& domain, const Mesh& mesh, std::size_t phases, const Walls& walls) {
  Patch p;
  p.name = t.text("name");
  const std::string type = t.choice("type", {"wall", "pressure-inflow", "velocity-inflow", "pressure-outflow"});
  p.type = type == "wall" ? PatchType::wall
         : type == "pressure-inflow" ? PatchType::pressure_inflow
         : type == "velocity-inflow" ? PatchType::velocity_inflow
                                     : PatchType::pressure_outflow;
  std::vector<std::string> sides;
  for (int a = 0; a < domain.dimension; ++a)
    if (!domain.periodic[a]) {
      sides.push_back(std::string(axis_names[a]) + "-");
      sides.push_back(std::string(axis_names[a]) + "+");
    }
  if (sides.empty())
    t.fail("side", "\"" + t.text_or("side", "") + "\"", "every side of this domain is periodic, and a patch needs a side of the box",
           "no [[boundaries]] in a domain periodic along every axis, or an axis that is not periodic");
  const std::string side = t.choice("side", sides);
  p.axis = side[0] - 'x';
  p.high_side = side[1] == '+';
  int slot = 0;
  for (int a = 0; a < 3; ++a) {
    if (a == p.axis) {
      if (t.has(std::string(axis_names[a]) + "_range"))
        t.fail(std::string(axis_names[a]) + "_range", "", "a patch on side " + side + " has no extent along " + axis_names[a],
               "ranges along the other axes only");
      continue;
    }
    std::array<double, 2> range{domain.origin[a], domain.origin[a] + domain.length[a]};
    const std::string key = std::string(axis_names[a]) + "_range";
    if (a < domain.dimension) {
      if (auto values = t.numbers_if(key, 2, any_number("m"))) {
        const double lo = domain.origin[a], hi = domain.origin[a] + domain.length[a], tol = 1e-12 * domain.length[a];
        if ((*values)[0] >= (*values)[1]) t.fail(key, value_list(*values), "empty range", "[low, high] with low < high");
        if ((*values)[0] < lo - tol || (*values)[1] > hi + tol)
          t.fail(key, value_list(*values), "the patch reaches outside the domain",
                 "a range inside [" + format_number(lo) + ", " + format_number(hi) + "] m");
        check_on_faces(t, key, *values, mesh.axes[static_cast<std::size_t>(a)]);
        range = {(*values)[0], (*values)[1]};
      }
    }
    (slot == 0 ? p.range_a : p.range_b) = range;
    ++slot;
  }
  const std::vector<std::string> references{"excess", "gauge"};
  switch (p.type) {
    case PatchType::pressure_inflow:
    case PatchType::pressure_outflow:
      p.pressure = t.number("pressure", any_number("Pa"));
      p.pressure_reference = t.choice("pressure_reference", references) == "excess" ? PressureReference::excess : PressureReference::gauge;
      if (p.type == PatchType::pressure_inflow) {
        p.solids_pass = t.boolean_or("solids_pass", false);
        p.total_pressure = t.choice_or("pressure_kind", "static", {"static", "total"}) == "total";
      }
      break;
    case PatchType::velocity_inflow:
      p.velocity = t.number("velocity", any_number("m/s"));
      p.eps_s = read_fractions(t, "eps_s", phases, false);
      break;
    case PatchType::wall:
      break;
  }
  p.slip = read_walls(t.table_if("slip"), walls);
  t.finish();
  return p;
}

bool overlap(const Patch& a, const Patch& b, int dimension) {
  if (a.axis != b.axis || a.high_side != b.high_side) return false;
  const bool overlap_a = std::min(a.range_a[1], b.range_a[1]) > std::max(a.range_a[0], b.range_a[0]);
  const bool overlap_b = dimension < 3 || std::min(a.range_b[1], b.range_b[1]) > std::max(a.range_b[0], b.range_b[0]);
  return overlap_a && overlap_b;
}

// ------------------------------------------------------------------ the scene
Scene read_scene(const toml::table& root, const std::string& file, std::optional<Model> model_override) {
  Scene scene;
  scene.file = file;
  TableReader top(root, "", file);
  scene.title = top.text_or("title", std::filesystem::path(file).stem().string());
  const std::string model = top.choice_or("model", "tfm", {"tfm", "cfd-dem"});
  scene.model = model_override.value_or(model == "tfm" ? Model::tfm : Model::cfd_dem);

  // domain
  auto domain = top.table("domain");
  Domain& d = scene.domain;
  d.dimension = static_cast<int>(domain.integer("dimension", 2, 3));
  const auto n = static_cast<std::size_t>(d.dimension);
  const auto length = domain.numbers("length", n, positive("m"));
  const auto origin = domain.numbers_if("origin", n, any_number("m")).value_or(std::vector<double>(n, 0.0));
  std::vector<double> gravity_default(n, 0.0);
  gravity_default[n - 1] = -9.81;
  const auto gravity = domain.numbers_if("gravity", n, any_number("m/s2")).value_or(gravity_default);
  for (std::size_t a = 0; a < n; ++a)
    if (std::abs(gravity[a]) > strongest_gravity)
      domain.fail("gravity", value_list(gravity), "stronger than any centrifuge's (a component above 10,000 g)",
                  "components of at most " + format_number(strongest_gravity) + " m/s2");
  // The hydrostatic start state and an equilibrium bed's columns lie along one mesh axis.
  if (std::count_if(gravity.begin(), gravity.end(), [](double g) { return g != 0.0; }) > 1)
    domain.fail("gravity", value_list(gravity), "has components on two axes, and the hydrostatic start state and the bed's columns lie along one axis of the mesh",
                "gravity along one axis of the mesh");
  d.origin = {0, 0, 0};
  d.length = {1, 1, 1};
  d.gravity = {0, 0, 0};
  for (std::size_t a = 0; a < n; ++a) {
    d.origin[a] = origin[a];
    d.length[a] = length[a];
    d.gravity[a] = gravity[a];
  }
  std::vector<std::string> axes(axis_names, axis_names + d.dimension);
  d.periodic = {false, false, false};
  for (const auto& axis : domain.texts_or("periodic", {}, axes)) d.periodic[axis[0] - 'x'] = true;
  domain.finish();

  // mesh
  auto mesh = top.table("mesh");
  const auto cells = mesh.numbers_if("cells", n, Range{1.0, 100000.0, false, false, "cells"});
  scene.mesh.location = mesh.where("cells");
  for (int a = 0; a < 3; ++a) {
    std::optional<long> uniform;
    if (a >= d.dimension) uniform = 1;
    else if (cells) {
      if (std::floor((*cells)[a]) != (*cells)[a]) mesh.fail("cells", value_list(*cells), "not whole numbers", "integer cell counts");
      if (!mesh.has(axis_names[a])) uniform = static_cast<long>((*cells)[a]);
    }
    if (a >= d.dimension && mesh.has(axis_names[a]))
      mesh.fail(axis_names[a], "", "a 2D scene has no z axis", "mesh.x and mesh.y only");
    scene.mesh.axes[a] = read_axis(mesh, a, d.origin[a], d.length[a], uniform);
  }
  mesh.finish();

  // materials
  auto fluid = top.table("fluid");
  scene.fluid.density = fluid.number("density", positive("kg/m3"));
  check_density(fluid, scene.fluid.density);
  scene.fluid.viscosity = fluid.number("viscosity", positive("Pa s"));
  fluid.finish();
  if (auto centrifuge = top.table_if("centrifuge")) {
    Centrifuge& c = scene.centrifuge;
    c.enabled = true;
    c.g_level = centrifuge->number("g_level", Range{1.0, 1000.0, false, false, "-"});
    c.scale_viscosity = centrifuge->boolean("scale_viscosity");
    c.given_gravity = scene.domain.gravity;
    c.given_viscosity = scene.fluid.viscosity;
    for (double& g : scene.domain.gravity) {
      g *= c.g_level;
      if (std::abs(g) > strongest_gravity)
        centrifuge->fail("g_level", format_number(c.g_level),
                         "domain.gravity times it is stronger than any centrifuge's (a component above 10,000 g)",
                         "a g_level of at most " + format_number(std::floor(strongest_gravity / std::abs(g / c.g_level))));
    }
    if (c.scale_viscosity) scene.fluid.viscosity *= c.g_level;
    centrifuge->finish();
  }
  auto solids = top.tables("solids");
  for (std::size_t i = 0; i < solids.size(); ++i) {
    scene.solids.push_back(read_solid(solids[i], i));
    for (std::size_t j = 0; j < i; ++j)
      if (scene.solids[j].name == scene.solids[i].name)
        solids[i].fail("name", "\"" + scene.solids[i].name + "\"", "two solid phases share a name", "distinct names");
  }
  const std::size_t phases = scene.solids.size();
  if (phases > static_cast<std::size_t>(max_solid_phases))
    solids[static_cast<std::size_t>(max_solid_phases)].fail(
        "name", "\"" + scene.solids[static_cast<std::size_t>(max_solid_phases)].name + "\"",
        "an " + std::to_string(max_solid_phases + 1) + "th solid phase: the solvers hold at most " + std::to_string(max_solid_phases),
        "at most " + std::to_string(max_solid_phases) + " [[solids]] entries");

  // closures
  auto closures_table = top.table_if("closures");
  toml::table empty;
  TableReader c = closures_table ? *closures_table : TableReader(empty, "closures", file);
  using closures::Family;
  Closures& k = scene.closures;
  k.drag = read_closure(c, "drag", Family::drag, "syamlal-obrien", false);
  k.solids_drag = read_closure(c, "solids_drag", Family::drag, phases > 1 ? "syamlal-1987" : "none", true);
  k.radial_distribution = read_closure(c, "radial_distribution", Family::radial_distribution,
                                       phases > 1 ? "lebowitz" : "carnahan-starling", false);
  k.kinetic_theory = read_closure(c, "kinetic_theory", Family::kinetic_theory, "syamlal-1993", false);
  // The granular energy transport equation is not solved: a scene that asks for it is refused,
  // not run with the algebraic form in its place.
  const std::string theta = c.choice_or("granular_temperature", "algebraic", {"none", "algebraic", "pde"});
  k.granular_temperature = theta == "none"        ? GranularTemperature::none
                           : theta == "algebraic" ? GranularTemperature::algebraic
                                                  : GranularTemperature::pde;
  k.friction = read_closure(c, "friction", Family::friction, "schaeffer", true);
  // The packing: a constant eps_star, or a model of the size distribution.
  {
    const toml::node* packing = c.node("packing");
    std::vector<std::string> allowed{"constant"};
    for (auto name : closures::closure_names(Family::packing)) allowed.emplace_back(name);
    k.packing.model = packing ? c.choice("packing", allowed) : "constant";
    if (k.packing.model == "constant") {
      if (phases > 0) k.eps_star = c.number("eps_star", fraction_open());
      else k.eps_star = c.number_or("eps_star", 0.0, Range{0.0, 1.0, false, true, "-"});
    } else {
      if (c.has("eps_star")) c.fail("eps_star", "", "eps_star is computed by the packing model \"" + k.packing.model + "\"", "no eps_star with a packing model, or packing = \"constant\"");
      k.eps_star = 0;  // filled below from the initial bed's mixture
    }
  }
  k.contact = read_closure(c, "contact", Family::contact, "hertz-mindlin", false);
  k.rolling_resistance = read_closure(c, "rolling_resistance", Family::contact, "none", true);
  c.finish();

  // initial state
  auto initial = top.table_if("initial");
  scene.initial.bed_state = BedState::equilibrium;
  if (initial) {
    scene.initial.bed_state = initial->choice_or("bed_state", "equilibrium", {"equilibrium", "as-filled"}) == "equilibrium"
                                  ? BedState::equilibrium : BedState::as_filled;
    for (auto& region : initial->tables("regions")) {
      InitialRegion r;
      r.name = region.text_or("name", "region " + std::to_string(scene.initial.regions.size() + 1));
      r.box.min = read_point(region, "min", d, true);
      r.box.max = read_point(region, "max", d, true);
      for (int a = 0; a < d.dimension; ++a)
        if (r.box.max[a] <= r.box.min[a])
          region.fail("max", "", std::string("the box is empty along ") + axis_names[a], "max > min on every axis");
      if (d.dimension == 2) { r.box.min[2] = 0; r.box.max[2] = 1; }
      r.eps_s = read_fractions(region, "eps_s", phases, true);
      if (region.has("theta") && k.granular_temperature != GranularTemperature::pde)
        region.fail("theta", "", "a start for the transported granular temperature, and this scene's is \"" +
                                     std::string(to_string(k.granular_temperature)) + "\"",
                    "no theta, or closures.granular_temperature = \"pde\"");
      if (auto theta_start = region.numbers_if("theta", phases, Range{0.0, 1e4, false, false, "m2/s2"})) r.theta = *theta_start;
      r.fluid_velocity = read_point(region, "fluid_velocity", Domain{d.dimension, {-1e300, -1e300, -1e300}, {2e300, 2e300, 2e300}, {}, {}}, false);
      // A bed filled denser than its packing limit starts, as filled, with the Schaeffer pressure
      // of that excess, A (eps_s - eps_s*)^n (an equilibrium bed is compressed or relaxed to its
      // weight instead, and the run says by how much). Beyond the stress under which sand grains
      // crush, tens of MPa, such a fill is a slip (an eps_s of 0.9 under eps* = 0.36: 1e18 Pa),
      // and its first step would burst the bed apart: refused, naming the densest fill below it.
      const double solids_total = std::accumulate(r.eps_s.begin(), r.eps_s.end(), 0.0);
      if (scene.initial.bed_state == BedState::as_filled && k.friction.model == "schaeffer" && phases > 0 && solids_total > 0.0 &&
          k.packing.model == "constant") {
        const double A = k.friction.parameters.at("A"), exponent = k.friction.parameters.at("n");
        const double packed = 1.0 - k.eps_star;
        constexpr double crushing = 1e8;  // [Pa] above quartz sand's crushing stresses (10-50 MPa)
        if (solids_total > packed && A * std::pow(solids_total - packed, exponent) > crushing)
          region.fail("eps_s", value_list(r.eps_s),
                      "a fill of " + format_number(solids_total) + " is denser than the packing limit 1 - eps_star = " +
                          format_number(packed) + " by so much that its Schaeffer pressure, " +
                          formatted("%.3g", A * std::pow(solids_total - packed, exponent)) + " Pa, is beyond what sand grains bear (they crush under tens of MPa)",
                      "a total of at most " + formatted("%.4g", packed + std::pow(crushing / A, 1.0 / exponent)) +
                          " (a Schaeffer pressure of 100 MPa), or initial.bed_state = \"equilibrium\"");
      }
      region.finish();
      scene.initial.regions.push_back(r);
    }
    initial->finish();
  }
  if (k.packing.model != "constant") {
    // The initial bed's mixture sets the eps_star that `check` reports; the solver recomputes it per cell.
    const auto bed = std::find_if(scene.initial.regions.begin(), scene.initial.regions.end(), [](const InitialRegion& r) {
      return std::accumulate(r.eps_s.begin(), r.eps_s.end(), 0.0) > 0.0;
    });
    if (bed == scene.initial.regions.end())
      c.fail("packing", "\"" + k.packing.model + "\"", "no initial region holds solids to compute the mixture packing from", "packing = \"constant\" with eps_star, or an [[initial.regions]] entry with solids");
    std::vector<double> diameters, mono;
    for (const auto& s : scene.solids) {
      diameters.push_back(s.diameter);
      mono.push_back(s.max_packing);
    }
    try {
      k.eps_star = 1.0 - closures::make_packing(k.packing.model)->max_solids_fraction(diameters, bed->eps_s, mono);
    } catch (const std::exception& error) {
      c.fail("packing", "\"" + k.packing.model + "\"", error.what(), "a packing model that fits the scene's solid phases");
    }
  }

  // boundaries
  scene.walls = read_walls(top.table_if("walls"), Walls{Slip::no_slip, Slip::free_slip});
  auto boundaries = top.tables("boundaries");
  for (auto& b : boundaries) {
    Patch p = read_patch(b, d, scene.mesh, phases, scene.walls);
    for (const auto& other : scene.patches) {
      if (other.name == p.name) b.fail("name", "\"" + p.name + "\"", "two boundary patches share a name", "distinct names");
      if (overlap(other, p, d.dimension))
        b.fail("side", "\"" + p.side_name() + "\"", "patch \"" + p.name + "\" overlaps patch \"" + other.name + "\"",
               "patches that do not share any part of a side");
    }
    scene.patches.push_back(p);
  }

  // time
  auto time = top.table("time");
  scene.time.end = time.number("end", positive("s"));
  scene.time.dt = time.number("dt", positive("s"));
  scene.time.dt_min = time.number_or("dt_min", scene.time.dt * 1e-3, positive("s"));
  scene.time.dt_max = time.number_or("dt_max", scene.time.dt * 10.0, positive("s"));
  scene.time.adaptive = time.boolean_or("adaptive", true);
  if (scene.time.dt_min > scene.time.dt)
    time.fail("dt_min", format_number(scene.time.dt_min), "above dt", "dt_min <= dt = " + format_number(scene.time.dt));
  if (scene.time.dt_max < scene.time.dt)
    time.fail("dt_max", format_number(scene.time.dt_max), "below dt", "dt_max >= dt = " + format_number(scene.time.dt));
  if (scene.time.dt > scene.time.end)
    time.fail("dt", format_number(scene.time.dt), "longer than the run", "dt <= end = " + format_number(scene.time.end));
  time.finish();

  // numerics
  auto numerics_table = top.table_if("numerics");
  TableReader nu = numerics_table ? *numerics_table : TableReader(empty, "numerics", file);
  const std::string convection = nu.choice_or("convection", "superbee", {"upwind", "superbee", "minmod", "van-leer"});
  auto scheme_of = [](const std::string& name) {
    return name == "upwind" ? Convection::upwind : name == "superbee" ? Convection::superbee
         : name == "minmod" ? Convection::minmod : Convection::van_leer;
  };
  scene.numerics.convection = scheme_of(convection);
  scene.numerics.fraction_convection =
      scheme_of(nu.choice_or("fraction_convection", "upwind", {"upwind", "superbee", "minmod", "van-leer"}));
  scene.numerics.tolerance = nu.number_or("tolerance", 1e-3, Range{0.0, 1.0, true, true, "-"});
  // MFiX's LEQ_TOL is 1e-4; 1e-3 takes the same outer iterations (the jet benchmark: 10.6 a step
  // either way; the coarse leaking pipe 24.6) for a fifth fewer linear iterations.
  scene.numerics.linear_tolerance = nu.number_or("linear_tolerance", 1e-3, Range{0.0, 1.0, true, true, "-"});
  scene.numerics.max_outer_iterations = static_cast<int>(nu.integer_or("max_outer_iterations", 50, 1, 10000));
  scene.numerics.extrapolate_first_iterate = nu.boolean_or("extrapolate_first_iterate", true);
  const std::string coupling = nu.choice_or("coupling", "anderson", {"segregated", "anderson", "coupled"});
  scene.numerics.coupling = coupling == "segregated" ? OuterCoupling::segregated
                          : coupling == "coupled"    ? OuterCoupling::coupled
                                                     : OuterCoupling::anderson;
  // Kept sweeps: with 10 the first 2 ms of the coarse leaking pipe took about as many outer
  // iterations as with 5 (12.0 against 12.2 a step, momentum relaxation 1), and each one kept
  // costs two vectors of the state's size.
  scene.numerics.anderson_depth = static_cast<int>(nu.integer_or("anderson_depth", 5, 1, 10));
  if (scene.numerics.coupling != OuterCoupling::anderson && nu.has("anderson_depth"))
    nu.fail("anderson_depth", std::to_string(scene.numerics.anderson_depth),
            "a setting of the anderson coupling, and this scene's coupling is \"" + coupling + "\"",
            "no anderson_depth with coupling = \"" + coupling + "\", or coupling = \"anderson\"");
  const std::string preconditioner = nu.choice_or("coupled_preconditioner", "lu", {"lu", "ilu", "multigrid"});
  scene.numerics.coupled_preconditioner = preconditioner == "ilu"         ? CoupledPreconditioner::ilu
                                          : preconditioner == "multigrid" ? CoupledPreconditioner::multigrid
                                                                          : CoupledPreconditioner::lu;
  if (scene.numerics.coupling != OuterCoupling::coupled && nu.has("coupled_preconditioner"))
    nu.fail("coupled_preconditioner", "\"" + preconditioner + "\"",
            "a setting of the coupled coupling's linear solve, and this scene's coupling is \"" + coupling + "\"",
            "no coupled_preconditioner with coupling = \"" + coupling + "\", or coupling = \"coupled\"");
  // MFiX's defaults are 0.8, 0.5 and 0.5. With the drag implicit in the momentum blocks and the
  // stalled-step watch, 0.7 and 0.8 converge the same steps in fewer outer iterations (the jet
  // benchmark: 11.6 a step against 18.6; the coarse leaking pipe: 20.5 against 25.9).
  // The frictional viscosity's 0.5 keeps the Schaeffer viscosity from flipping between iterations
  // (the jet benchmark to 0.5 s: 4 instead of 16 retried steps, 10.6 instead of 11.8 outer a
  // step); the granular temperature's 0.5 (MFiX's UR_FAC(8)) does the same for the kinetic stress
  // of a loosening bed.
  const UnderRelaxation defaults{0.8, 0.7, 0.8, 0.5, 0.5};
  scene.numerics.under_relaxation = defaults;
  if (auto ur = nu.table_if("under_relaxation")) {
    const Range factor{0.0, 1.0, true, false, "-"};
    scene.numerics.under_relaxation.pressure = ur->number_or("pressure", defaults.pressure, factor);
    scene.numerics.under_relaxation.momentum = ur->number_or("momentum", defaults.momentum, factor);
    scene.numerics.under_relaxation.solids_fraction = ur->number_or("solids_fraction", defaults.solids_fraction, factor);
    scene.numerics.under_relaxation.frictional_viscosity = ur->number_or("frictional_viscosity", defaults.frictional_viscosity, factor);
    scene.numerics.under_relaxation.granular_temperature = ur->number_or("granular_temperature", defaults.granular_temperature, factor);
    // The coupled iteration takes its whole correction: the factors of the segregated sweep's
    // three solves have nothing to act on there (the closures' two still do).
    if (scene.numerics.coupling == OuterCoupling::coupled)
      for (const char* key : {"pressure", "momentum", "solids_fraction"})
        if (ur->has(key))
          ur->fail(key, format_number(ur->number_or(key, 0.0, factor)),
                   "a factor of the segregated sweep's solves, and the coupled iteration solves them together, unrelaxed",
                   "frictional_viscosity and granular_temperature only with coupling = \"coupled\", or coupling = \"anderson\" or \"segregated\"");
    ur->finish();
  }
  nu.finish();

  // output
  auto output_table = top.table_if("output");
  TableReader o = output_table ? *output_table : TableReader(empty, "output", file);
  scene.output.directory = o.text_or("directory", "out/" + std::filesystem::path(file).stem().string());
  if (scene.output.directory.empty()) o.fail("directory", "\"\"", "empty", "a directory's path (out/SCENE when the key is left out)");
  // An output interval shorter than the shortest step cannot be kept (and would spin the output
  // schedule through an astronomical count of output times before the first step).
  const double dt_min = scene.time.dt_min;
  auto at_least_a_step = [&](TableReader& table, std::string_view key, double every) {
    if (every < dt_min)
      table.fail(key, format_number(every), "shorter than the shortest time step time.dt_min: the run cannot write more often than it steps",
                 "at least dt_min = " + format_number(dt_min) + " s");
  };
  scene.output.fields_every = o.number_or("fields_every", std::max(scene.time.end / 20.0, dt_min), positive("s"));
  at_least_a_step(o, "fields_every", scene.output.fields_every);
  scene.output.fields = o.texts_or("fields", output_field_names(), output_field_names());
  // A checkpoint at every field output unless asked otherwise: a long run always has one to
  // restart from.
  scene.output.checkpoint_every = o.number_or("checkpoint_every", scene.output.fields_every, positive("s"));
  at_least_a_step(o, "checkpoint_every", scene.output.checkpoint_every);
  for (auto& probe : o.tables("probes")) {
    Probe p;
    p.name = probe.text("name");
    p.from = read_point(probe, "from", d, true);
    p.to = read_point(probe, "to", d, true);
    p.points = static_cast<int>(probe.integer("points", 2, 100000));
    p.fields = probe.texts_or("fields", {"p_excess", "eps_f"}, output_field_names());
    p.every = probe.number_or("every", scene.output.fields_every, positive("s"));
    at_least_a_step(probe, "every", p.every);
    probe.finish();
    for (const auto& other : scene.output.probes)
      if (other.name == p.name) probe.fail("name", "\"" + p.name + "\"", "two probes share a name", "distinct names");
    scene.output.probes.push_back(p);
  }
  for (auto& monitor : o.tables("monitors")) {
    Monitor m;
    m.name = monitor.text("name");
    m.patch = monitor.text("patch");
    std::vector<std::string> patch_names;
    for (const auto& p : scene.patches) patch_names.push_back(p.name);
    if (std::find(patch_names.begin(), patch_names.end(), m.patch) == patch_names.end()) {
      std::string allowed;
      for (const auto& name : patch_names) allowed += (allowed.empty() ? "\"" : ", \"") + name + "\"";
      throw InputError(monitor.where("patch"), monitor.key_path("patch"), "\"" + m.patch + "\"", "no boundary patch of that name",
                       allowed.empty() ? "the name of a [[boundaries]] entry (there are none)" : allowed, nearest_name(m.patch, patch_names));
    }
    m.every = monitor.number_or("every", 0.0, non_negative("s"));  // 0: every step
    if (m.every > 0.0) at_least_a_step(monitor, "every", m.every);
    monitor.finish();
    scene.output.monitors.push_back(m);
  }
  o.finish();

  // DEM
  auto dem_table = top.table_if("dem");
  TableReader de = dem_table ? *dem_table : TableReader(empty, "dem", file);
  scene.dem.time_step = de.number_or("time_step", 0.0, non_negative("s"));
  // One fluid step holds at most 100,000 DEM steps (dem.substeps' bound).
  if (scene.dem.time_step > 0.0 && scene.time.dt / scene.dem.time_step > 100000.0)
    de.fail("time_step", format_number(scene.dem.time_step),
            "so short that one fluid step of time.dt = " + format_number(scene.time.dt) + " s would hold more than 100,000 DEM steps",
            "a DEM step of at least time.dt / 100000 = " + format_number(scene.time.dt / 100000.0) + " s, or 0 to choose");
  scene.dem.time_step_safety = de.number_or("time_step_safety", 0.2, Range{0.0, 1.0, true, false, "-"});
  scene.dem.skin = de.number_or("skin", 0.3, positive("-, fraction of the largest diameter"));
  const std::string void_fraction = de.choice_or("void_fraction", "divided", {"divided", "smooth", "centroid"});
  scene.dem.void_fraction = void_fraction == "divided" ? VoidFraction::divided
                          : void_fraction == "smooth"  ? VoidFraction::smooth
                                                       : VoidFraction::centroid;
  scene.dem.grains = de.choice_or("grain_shape", "sphere", {"sphere", "disc"}) == "disc" ? GrainKind::disc : GrainKind::sphere;
  if (scene.dem.grains == GrainKind::disc) {
    // A disc fills the slab across y: one fluid cell there, no periodic image, nothing pulling out of the plane.
    const std::string why = "discs (dem.grain_shape = \"disc\") fill a slab as thick as the domain along y and move in the x-z plane";
    if (d.dimension != 3) de.fail("grain_shape", "\"disc\"", why + ", and this domain is 2D", "domain.dimension = 3 with the slab's thickness as its y length");
    if (d.periodic[1]) de.fail("grain_shape", "\"disc\"", why + ", and this domain is periodic along y", "domain.periodic false along y");
    if (scene.mesh.axes[1].cells() != 1)
      de.fail("grain_shape", "\"disc\"", why + ", and the mesh has " + std::to_string(scene.mesh.axes[1].cells()) + " cells along y",
              "one mesh cell along y");
    if (d.gravity[1] != 0.0) de.fail("grain_shape", "\"disc\"", why + ", and gravity has a y part", "gravity [g_x, 0, g_z]");
    if (scene.dem.void_fraction == VoidFraction::divided)
      de.fail("void_fraction", "\"" + void_fraction + "\"" + (de.has("void_fraction") ? "" : " (the default)"),
              "\"divided\" splits a sphere's volume between cells by points inside it; for discs it is not implemented",
              "\"smooth\" (a disc's area between each cell's faces) or \"centroid\"");
  }
  scene.dem.clusters_from = de.number_or("clusters_from", 0.0, non_negative("m"));
  if (scene.dem.clusters_from > 0.0) {
    const std::string value = format_number(scene.dem.clusters_from);
    if (scene.dem.grains != GrainKind::disc)
      de.fail("clusters_from", value, "clusters are of discs (seed 004's PFC2D cluster elements); clusters of spheres are not implemented",
              "dem.grain_shape = \"disc\", or no clusters_from");
    // A packing's clusters are read back from their members' places, which a periodic image would split.
    if (d.periodic[0] || d.periodic[2])
      de.fail("clusters_from", value, "clusters in a domain periodic along x or z are not implemented", "walls on the x and z sides, or no clusters_from");
    // A sieve class is all clusters or none: the class's grains per unit mass follow from it.
    const SolidPhase* phase = phases > 0 ? &scene.solids.front() : nullptr;
    const std::vector<double> sieves = phase == nullptr ? std::vector<double>{}
                                       : phase->size_distribution ? phase->size_distribution->sieve_diameters
                                                                  : std::vector<double>{phase->diameter};
    const bool on_a_sieve = std::any_of(sieves.begin(), sieves.end(), [&](double sieve) { return std::abs(sieve - scene.dem.clusters_from) <= 1e-12 * sieve; });
    if (!on_a_sieve)
      de.fail("clusters_from", value, "falls inside a sieve class of the solid's size distribution (a class is all clusters or none)",
              "one of the sieve diameters " + value_list(sieves) + " m");
  }
  scene.dem.substeps = static_cast<int>(de.integer_or("substeps", 0, 0, 100000));
  scene.dem.wall = phases > 0 ? scene.solids.front().dem : DemMaterial{};
  if (de.has("wall")) scene.dem.wall = read_dem_material(de.table("wall"), scene.dem.wall);
  {
    auto packing_table = de.table_if("packing");
    TableReader pk = packing_table ? *packing_table : TableReader(empty, "dem.packing", file);
    DemPacking& packing = scene.dem.packing;
    packing.file = pk.text_or("file", "");
    packing.seed = static_cast<unsigned long>(pk.integer_or("seed", 1, 0, 2147483647));
    packing.insertion_fraction = pk.number_or("insertion_fraction", 0.3, Range{0.0, 0.35, true, false, "-"});
    packing.friction = pk.number_or("friction", -1.0, Range{-1.0, 10.0, false, false, "-, < 0 for the materials' own"});
    packing.rest_energy = pk.number_or("rest_energy", 1e-4, positive("-"));
    packing.max_time = pk.number_or("max_time", 2.0, positive("s"));
    packing.lid = pk.choice_or("compaction", "none", {"none", "lid"}) == "lid";
    packing.lid_speed = pk.number_or("lid_speed", 0.01, positive("m/s"));
    if (packing.lid && d.periodic[2])
      pk.fail("compaction", "\"lid\"", "the lid is the box's top, and this domain is periodic along z", "walls on z, or compaction = \"none\"");
    if (pk.has("lid_speed") && !packing.lid)
      pk.fail("lid_speed", format_number(packing.lid_speed), "sets the compaction lid's speed, and compaction is \"none\"", "compaction = \"lid\", or no lid_speed");
    pk.finish();
  }
  for (auto& region : de.tables("measurement_regions")) {
    MeasurementRegion r;
    r.name = region.text("name");
    if (region.has("centre")) {
      if (region.has("min") || region.has("max"))
        region.fail("centre", "", "a measurement region is a box (min, max) or a sphere (centre, radius), not both", "one of the two");
      const Vector centre = read_point(region, "centre", d, true);
      r.radius = region.number("radius", positive("m"));
      for (int a = 0; a < 3; ++a) {
        r.box.min[a] = centre[a] - r.radius;
        r.box.max[a] = centre[a] + r.radius;
      }
    } else {
      r.box.min = read_point(region, "min", d, true);
      r.box.max = read_point(region, "max", d, true);
    }
    for (int a = 0; a < d.dimension; ++a)
      if (r.box.max[a] <= r.box.min[a])
        region.fail("max", "", std::string("the box is empty along ") + axis_names[a], "max > min on every axis");
    region.finish();
    for (const auto& other : scene.dem.measurement_regions)
      if (other.name == r.name) region.fail("name", "\"" + r.name + "\"", "two measurement regions share a name", "distinct names");
    scene.dem.measurement_regions.push_back(r);
  }
  scene.dem.headroom = de.number_or("headroom", 0.0, non_negative("m"));
  if (scene.dem.headroom > 0.0 && (d.dimension != 3 || d.periodic[2] || !(d.gravity[0] == 0.0 && d.gravity[1] == 0.0 && d.gravity[2] < 0.0)))
    de.fail("headroom", format_number(scene.dem.headroom), "the room above the mesh is along z, up against gravity, and this domain's z is not that",
            "a 3D domain, not periodic along z, with gravity [0, 0, -g]; or no headroom");
  // The DEM's box: the domain and the headroom above it.
  Domain dem_box = d;
  dem_box.length[2] += scene.dem.headroom;
  for (auto& entry : de.tables("structures")) {
    Structure st;
    st.name = entry.text("name");
    entry.choice_or("shape", "box-shell", {"box-shell"});
    if (d.dimension != 3) entry.fail("name", "\"" + st.name + "\"", "a structure is a DEM body, and the DEM runs in 3D", "domain.dimension = 3");
    if (scene.dem.grains == GrainKind::disc)
      entry.fail("name", "\"" + st.name + "\"", "structures are made of spheres; a structure of discs is not implemented", "dem.grain_shape = \"sphere\"");
    if (scene.model == Model::tfm)
      entry.fail("name", "\"" + st.name + "\"", "the two-fluid model does not move rigid structures (the CFD-DEM does)",
                 "model = \"cfd-dem\" (or --model cfd-dem), or no [[dem.structures]]");
    st.box.min = read_point(entry, "min", dem_box, true);
    st.box.max = read_point(entry, "max", dem_box, true);
    st.sphere_diameter = entry.number("sphere_diameter", positive("m"));
    double thinnest = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) thinnest = std::min(thinnest, st.box.max[a] - st.box.min[a]);
    if (!(thinnest >= st.sphere_diameter))
      entry.fail("sphere_diameter", format_number(st.sphere_diameter),
                 "larger than the structure's box along its thinnest axis (" + format_number(std::max(thinnest, 0.0)) + " m)",
                 "a diameter no larger than every side of the box (min, max)");
    // Spheres further apart than a diameter leave gaps a grain could pass through.
    const Range spacing{0.0, st.sphere_diameter, true, false, "m, at most sphere_diameter"};
    st.base_spacing = entry.number_or("base_spacing", 0.5 * st.sphere_diameter, spacing);
    st.wall_spacing = entry.number_or("wall_spacing", st.sphere_diameter, spacing);
    st.mass = entry.number("mass", positive("kg"));
    if (auto loads_table = entry.table_if("water_loads")) {
      TableReader& loads = *loads_table;
      st.upstream_patch = loads.text("upstream_patch");
      const double mesh_top = d.origin[2] + d.length[2];
      if (!(scene.dem.headroom > 0.0 && st.box.min[2] >= mesh_top - 1e-9 * d.length[2]))
        loads.fail("upstream_patch", "\"" + st.upstream_patch + "\"",
                   "water loads act on a structure standing on the mesh's top, out of the fluid, and this one's box starts at z = " +
                       format_number(st.box.min[2]) + " m" + (scene.dem.headroom > 0.0 ? "" : " with no dem.headroom above the mesh"),
                   "a structure whose min z is the domain's top (" + format_number(mesh_top) + " m), with dem.headroom above it");
      std::vector<std::string> top_patches;
      for (std::size_t i = 0; i < scene.patches.size(); ++i) {
        const Patch& patch = scene.patches[i];
        const bool pressure = patch.type == PatchType::pressure_inflow || patch.type == PatchType::pressure_outflow;
        if (!pressure || patch.axis != 2 || !patch.high_side) continue;
        top_patches.push_back(patch.name);
        if (patch.name == st.upstream_patch) st.upstream_patch_index = static_cast<int>(i);
      }
      if (st.upstream_patch_index < 0) {
        std::string allowed;
        for (const auto& name : top_patches) allowed += (allowed.empty() ? "\"" : ", \"") + name + "\"";
        throw InputError(loads.where("upstream_patch"), loads.key_path("upstream_patch"), "\"" + st.upstream_patch + "\"",
                         "no pressure patch of that name on the mesh's top (z+)",
                         allowed.empty() ? "a pressure-inflow or pressure-outflow patch on side z+ (there is none)" : allowed,
                         nearest_name(st.upstream_patch, top_patches));
      }
      // Along z the patch's first range is along x.
      const Patch& upstream = scene.patches[static_cast<std::size_t>(st.upstream_patch_index)];
      st.upstream_side = upstream.range_a[1] <= st.box.min[0] + 1e-12 ? -1 : upstream.range_a[0] >= st.box.max[0] - 1e-12 ? 1 : 0;
      if (st.upstream_side == 0)
        loads.fail("upstream_patch", "\"" + st.upstream_patch + "\"",
                   "the patch (x from " + format_number(upstream.range_a[0]) + " to " + format_number(upstream.range_a[1]) +
                       " m) is not wholly on one side of the structure (x from " + format_number(st.box.min[0]) + " to " +
                       format_number(st.box.max[0]) + " m)",
                   "the patch of the upstream water, beside the structure");
      loads.finish();
    }
    entry.finish();
    for (const auto& other : scene.dem.structures) {
      if (other.name == st.name) entry.fail("name", "\"" + st.name + "\"", "two structures share a name", "distinct names");
      bool apart = false;
      for (int a = 0; a < 3; ++a) apart = apart || st.box.min[a] >= other.box.max[a] || other.box.min[a] >= st.box.max[a];
      if (!apart) entry.fail("min", "", "the structure's box overlaps structure \"" + other.name + "\"'s", "structures apart from each other");
    }
    scene.dem.structures.push_back(st);
  }
  scene.dem.monitor_every = de.number_or("monitor_every", 1e-3, positive("s"));
  scene.dem.energy_budget = de.boolean_or("energy_budget", false);
  de.finish();

  // The pressure protocol: stepped or ramped.
  if (auto protocol_table = top.table_if("protocol")) {
    TableReader& pr = *protocol_table;
    PressureProtocol& protocol = scene.protocol;
    protocol.enabled = true;
    protocol.kind = pr.choice("kind", {"stepped-pressure", "ramped-pressure"}) == "ramped-pressure" ? ProtocolKind::ramped_pressure
                                                                                                   : ProtocolKind::stepped_pressure;
    protocol.patch = pr.text("patch");
    std::vector<std::string> pressure_patches;
    for (std::size_t i = 0; i < scene.patches.size(); ++i) {
      const Patch& p = scene.patches[i];
      if (p.type != PatchType::pressure_inflow && p.type != PatchType::pressure_outflow) continue;
      pressure_patches.push_back(p.name);
      if (p.name == protocol.patch) protocol.patch_index = static_cast<int>(i);
    }
    if (protocol.patch_index < 0) {
      std::string allowed;
      for (const auto& name : pressure_patches) allowed += (allowed.empty() ? "\"" : ", \"") + name + "\"";
      throw InputError(pr.where("patch"), pr.key_path("patch"), "\"" + protocol.patch + "\"", "no pressure patch of that name",
                       allowed.empty() ? "the name of a pressure-inflow or pressure-outflow boundary (there are none)" : allowed,
                       nearest_name(protocol.patch, pressure_patches));
    }
    if (scene.patches[static_cast<std::size_t>(protocol.patch_index)].pressure_reference != PressureReference::excess)
      pr.fail("patch", "\"" + protocol.patch + "\"",
              "the protocol's gradient is the excess pressure across the bed, and this patch's pressure is a gauge pressure",
              "a patch with pressure_reference = \"excess\"");
    protocol.failure_heave = pr.number_or("failure_heave", 0.1, positive("-, of the initial bed height"));
    if (protocol.kind == ProtocolKind::ramped_pressure) {
      // The ramp starts from the patch's own pressure unless told otherwise.
      const double patch_pressure = scene.patches[static_cast<std::size_t>(protocol.patch_index)].pressure;
      protocol.start_pressure = pr.number_or("start_pressure", patch_pressure, any_number("Pa"));
      protocol.rate = pr.number("rate", positive("Pa/s"));
      protocol.end_pressure = pr.number("end_pressure", any_number("Pa"));
      if (!(protocol.end_pressure > protocol.start_pressure))
        pr.fail("end_pressure", format_number(protocol.end_pressure), "not above start_pressure = " + format_number(protocol.start_pressure),
                "the pressure the ramp rises to [Pa], above its start");
      protocol.record_every = pr.number_or("record_every", protocol.ramp_duration() / 100.0, positive("s"));
      protocol.ramp_after = pr.number_or("ramp_after", 0.0, non_negative("s"));
      pr.finish();
    } else {
      protocol.pressures = pr.numbers("pressures", 0, any_number("Pa"));
      if (protocol.pressures.empty()) pr.fail("pressures", "[]", "no pressure steps", "one or more pressures [Pa], ascending");
      for (std::size_t i = 1; i < protocol.pressures.size(); ++i)
        if (!(protocol.pressures[i] > protocol.pressures[i - 1]))
          pr.fail("pressures", value_list(protocol.pressures), "the pressures do not ascend", "each step's pressure above the last");
      protocol.hold_min = pr.number_or("hold_min", 0.1, positive("s"));
      protocol.hold_max = pr.number_or("hold_max", 10.0 * protocol.hold_min, positive("s"));
      if (protocol.hold_max < protocol.hold_min)
        pr.fail("hold_max", format_number(protocol.hold_max), "shorter than hold_min = " + format_number(protocol.hold_min), "hold_max >= hold_min");
      // Seed 003 held each step until the fastest particle was below 6e-6 m/s.
      protocol.settled_speed = pr.number_or("settled_speed", 6e-6, positive("m/s"));
      protocol.steady_discharge = pr.number_or("steady_discharge", 0.01, positive("-"));
      pr.finish();
      const double end = protocol.hold_max * static_cast<double>(protocol.pressures.size());
      if (scene.time.end < protocol.hold_min * static_cast<double>(protocol.pressures.size()))
        top.fail("time", "end = " + format_number(scene.time.end),
                 "too short for the protocol's " + std::to_string(protocol.pressures.size()) + " steps of at least hold_min = " +
                     format_number(protocol.hold_min) + " s",
                 "time.end of at least " + format_number(protocol.hold_min * static_cast<double>(protocol.pressures.size())) +
                     " s (up to " + format_number(end) + " s if every step holds hold_max)");
    }
  }

  // PETSc here indexes with 32 bits: the grid's points (cells and boundary cells) times the unknowns
  // of each (the phases) must stay below 2^31.
  {
    double points = 1.0 + static_cast<double>(phases);
    for (int a = 0; a < d.dimension; ++a)
      points *= static_cast<double>(scene.mesh.axes[static_cast<std::size_t>(a)].cells()) + (d.periodic[static_cast<std::size_t>(a)] ? 0.0 : 2.0);
    if (points >= 2147483647.0) {
      std::string counts;
      for (int a = 0; a < d.dimension; ++a) counts += (a ? ", " : "[") + std::to_string(scene.mesh.axes[static_cast<std::size_t>(a)].cells());
      throw InputError(scene.mesh.location, "mesh.cells", counts + "]",
                       "too many grid points for PETSc's 32-bit indices (" + format_number(points) +
                           " unknowns per field: points with their boundary cells, times the phases)",
                       "fewer than 2^31 = 2147483648");
    }
  }

  // A solid's max_packing feeds the mixture packing models only (its packing alone, from which a
  // mixture's is built); with a constant eps_star it would act nowhere.
  if (k.packing.model == "constant")
    for (std::size_t i = 0; i < phases; ++i)
      if (solids[i].has("max_packing"))
        solids[i].fail("max_packing", format_number(scene.solids[i].max_packing),
                       "read only by the mixture packing models, and this scene's packing is \"constant\" (closures.eps_star sets it)",
                       "no max_packing with packing = \"constant\", or a packing model (yu-standish, fedors-landel)");
  // What the chosen engine needs of the materials.
  if (scene.model == Model::tfm) {
    for (std::size_t i = 0; i < phases; ++i) {
      const SolidPhase& solid = scene.solids[i];
      if (scene.closures.granular_temperature == GranularTemperature::algebraic && solid.restitution >= 1.0)
        solids[i].fail("restitution", format_number(solid.restitution),
                       "elastic collisions dissipate nothing, and the algebraic granular temperature has no finite balance without dissipation",
                       "a number in [0, 1) with granular_temperature = \"algebraic\"");
      const bool in_the_bed = std::any_of(scene.initial.regions.begin(), scene.initial.regions.end(),
                                          [&](const InitialRegion& r) { return r.eps_s.at(i) > 0.0; });
      if (scene.initial.bed_state == BedState::equilibrium && in_the_bed && solid.density <= scene.fluid.density)
        solids[i].fail("density", format_number(solid.density),
                       "not heavier than the fluid (" + format_number(scene.fluid.density) +
                           " kg/m3): it floats, and there is no bed at rest to start from",
                       "a density above fluid.density, or initial.bed_state = \"as-filled\"");
    }
  }
  // An equilibrium bed is balanced column by column along gravity with the Schaeffer pressure
  // (tfm/initial_state.cpp): that needs the Schaeffer law, and a top to load the columns from.
  const bool any_bed = std::any_of(scene.initial.regions.begin(), scene.initial.regions.end(), [](const InitialRegion& r) {
    return std::accumulate(r.eps_s.begin(), r.eps_s.end(), 0.0) > 0.0;
  });
  if (scene.model == Model::tfm && initial && scene.initial.bed_state == BedState::equilibrium && any_bed &&
      scene.closures.friction.model != "none") {
    if (scene.closures.friction.model != "schaeffer")
      initial->fail("bed_state", "\"equilibrium\"",
                    "balances the bed with the Schaeffer pressure, and closures.friction = \"" + scene.closures.friction.model +
                        "\" has no such balance",
                    "closures.friction = \"schaeffer\", or bed_state = \"as-filled\"");
    for (int a = 0; a < scene.domain.dimension; ++a)
      if (scene.domain.gravity[static_cast<std::size_t>(a)] != 0.0 && scene.domain.periodic[static_cast<std::size_t>(a)])
        initial->fail("bed_state", "\"equilibrium\"",
                      std::string("gravity acts along the periodic axis ") + axis_names[a] + ", so a bed has no top to load it from",
                      "bed_state = \"as-filled\", or a domain that is not periodic along gravity");
  }
  if (scene.model == Model::cfd_dem) {
    if (phases == 0) top.fail("solids", "", "a CFD-DEM scene needs at least one solid phase", "one or more [[solids]] entries");
    // Along a periodic axis the DEM's neighbour list takes each pair by its nearest image, which
    // holds only while the axis spans at least three cutoffs (the largest sphere's diameter plus
    // the skin); a shorter one is refused here, before the packing is made.
    double largest = 0.0;
    for (const SolidPhase& s : scene.solids)
      largest = std::max(largest, s.size_distribution ? s.size_distribution->sieve_diameters.back() : s.diameter);
    const double three_cutoffs = 3.0 * largest * (1.0 + scene.dem.skin);
    for (int a = 0; a < d.dimension; ++a)
      if (d.periodic[static_cast<std::size_t>(a)] && d.length[static_cast<std::size_t>(a)] < three_cutoffs)
        domain.fail("length", value_list(length),
                    std::string("the periodic axis ") + axis_names[a] + " is " + format_number(d.length[static_cast<std::size_t>(a)]) +
                        " m long, shorter than the DEM's three neighbour cutoffs, 3 x (the largest diameter " + format_number(largest) +
                        " m) x (1 + dem.skin " + format_number(scene.dem.skin) + ") = " + format_number(three_cutoffs) + " m",
                    "a periodic axis of at least " + format_number(three_cutoffs) + " m in a CFD-DEM scene, or the axis not periodic");
    for (std::size_t i = 0; i < phases; ++i) {
      const DemMaterial& m = scene.solids[i].dem;
      auto fail = [&](const char* key, const char* law) {
        solids[i].fail(std::string("dem.") + key, "", std::string("missing: the contact law \"") + law + "\" needs it", "a positive number");
      };
      if (k.contact.model == "hertz-mindlin") {
        if (m.youngs_modulus <= 0) fail("youngs_modulus", "hertz-mindlin");
        if (m.poisson_ratio == 0) fail("poisson_ratio", "hertz-mindlin");
      } else if (m.normal_stiffness <= 0) {
        fail("normal_stiffness", "linear-spring-dashpot");
      }
      if (k.rolling_resistance.model != "none" && m.rolling_friction <= 0) fail("rolling_friction", "constant-directional-torque");
      if (scene.solids[i].restitution <= 0)
        solids[i].fail("restitution", "0", "a DEM contact needs a restitution above 0 for its damping", "a number in (0, 1]");
    }
  }
  top.finish();
  return scene;
}

}  // namespace

long Mesh::cell_count() const {
  return static_cast<long>(axes[0].cells()) * axes[1].cells() * axes[2].cells();
}

bool MeasurementRegion::contains(const Vector& x) const {
  if (radius > 0.0) {
    double distance_squared = 0.0;
    for (int a = 0; a < 3; ++a) distance_squared += std::pow(x[a] - 0.5 * (box.min[a] + box.max[a]), 2);
    return distance_squared < radius * radius;
  }
  for (int a = 0; a < 3; ++a)
    if (!(x[a] >= box.min[a] && x[a] < box.max[a])) return false;
  return true;
}

double MeasurementRegion::volume() const {
  if (radius > 0.0) return 4.0 / 3.0 * pi * radius * radius * radius;
  return (box.max[0] - box.min[0]) * (box.max[1] - box.min[1]) * (box.max[2] - box.min[2]);
}

std::string Patch::side_name() const { return std::string(axis_names[axis]) + (high_side ? "+" : "-"); }

const std::vector<std::string>& output_field_names() {
  static const std::vector<std::string> names{"eps_f", "eps_s", "p", "p_excess", "p_s", "u_f", "u_s", "theta", "beta"};
  return names;
}

std::optional<Model> model_from_name(std::string_view name) {
  if (name == "tfm") return Model::tfm;
  if (name == "cfd-dem") return Model::cfd_dem;
  return std::nullopt;
}

namespace {

// The TOML reader descends recursively into dotted keys, table headers and nested arrays and
// inline tables: a key of tens of thousands of parts overflows the stack. No scene comes near
// these bounds; a text beyond them is refused before it is parsed.
constexpr int most_key_parts = 64;
constexpr int most_nesting = 32;

void check_nesting(std::string_view text, const std::string& file_name) {
  enum class In { code, comment, basic, literal, multi_basic, multi_literal };
  In in = In::code;
  int line = 1, column = 0, parts = 1;
  bool key_context = true;  // before a key's '=' (or inside a table header)
  std::vector<char> open;   // the brackets open at this point, '[' or '{'
  auto refuse = [&](const std::string& problem, const std::string& allowed) {
    throw InputError({file_name, line, column}, "", "", problem, allowed);
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    ++column;
    auto starts = [&](std::string_view token) { return text.substr(i, token.size()) == token; };
    if (c == '\n') {
      ++line;
      column = 0;
      if (in == In::comment || in == In::code) {
        in = In::code;
        if (open.empty()) key_context = true, parts = 1;
      }
      continue;
    }
    switch (in) {
      case In::comment: continue;
      case In::basic:
        if (c == '\\') ++i, ++column;
        else if (c == '"') in = In::code;
        continue;
      case In::literal:
        if (c == '\'') in = In::code;
        continue;
      case In::multi_basic:
        if (c == '\\') ++i, ++column;
        else if (starts("\"\"\"")) in = In::code, i += 2, column += 2;
        continue;
      case In::multi_literal:
        if (starts("'''")) in = In::code, i += 2, column += 2;
        continue;
      case In::code: break;
    }
    if (c == '#') in = In::comment;
    else if (starts("\"\"\"")) in = In::multi_basic, i += 2, column += 2;
    else if (starts("'''")) in = In::multi_literal, i += 2, column += 2;
    else if (c == '"') in = In::basic;
    else if (c == '\'') in = In::literal;
    else if (c == '[' || c == '{') {
      open.push_back(c);
      if (open.size() > static_cast<std::size_t>(most_nesting))
        refuse("arrays, inline tables or table headers nested deeper than " + std::to_string(most_nesting), "at most " +
               std::to_string(most_nesting) + " levels");
      if (c == '{') key_context = true, parts = 1;
    } else if (c == ']' || c == '}') {
      if (!open.empty()) open.pop_back();
    } else if (c == '=') {
      key_context = false;
    } else if (c == ',' && !open.empty() && open.back() == '{') {
      key_context = true, parts = 1;
    } else if (c == '.' && key_context && ++parts > most_key_parts) {
      refuse("a key or table name of more than " + std::to_string(most_key_parts) + " dotted parts",
             "at most " + std::to_string(most_key_parts) + " parts");
    }
  }
}

}  // namespace

Scene parse_scene(std::string_view text, const std::string& file_name, std::optional<Model> model) {
  check_nesting(text, file_name);
  toml::table root;
  try {
    root = toml::parse(text, file_name);
  } catch (const toml::parse_error& error) {
    throw InputError(location(file_name, error.source()), "", "", "not valid TOML: " + std::string(error.description()), "");
  }
  return read_scene(root, file_name, model);
}

Scene load_scene(const std::filesystem::path& file, std::optional<Model> model) {
  std::error_code error;
  if (std::filesystem::is_directory(file, error))
    throw InputError({file.string()}, "", "", "is a directory, not a scene file", "a TOML scene file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError({file.string()}, "", "", "cannot open the scene file", "a readable TOML file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scene(text.str(), file.string(), model);
}

}  // namespace quicksand::scene
