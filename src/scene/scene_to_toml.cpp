// The resolved scene written back as TOML, in the order of an example scene (domain -> mesh ->
// materials -> closures -> initial state -> boundaries -> time -> numerics -> output), every
// default filled and angles back in degrees: what will run, and a valid scene file itself.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "quicksand/scene/scene.hpp"

namespace quicksand::scene {
namespace {

constexpr double degrees_per_radian = 180.0 / 3.14159265358979323846;
const char* const axis_names[3] = {"x", "y", "z"};

// Shortest text that reads back as the same double.
std::string number(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  std::string text(buffer, result.ptr);
  if (text.find_first_of(".en") == std::string::npos) text += ".0";
  return text;
}

// A TOML basic string: quotes and backslashes escaped, and the control characters TOML forbids
// raw (all below U+0020 but tab, and DEL) written as \uXXXX, so that the text reads back.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if ((byte < 0x20 && c != '\t') || byte == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04X", byte);
      out += escaped;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string numbers(const double* values, int count) {
  std::string text = "[";
  for (int i = 0; i < count; ++i) text += (i ? ", " : "") + number(values[i]);
  return text + "]";
}
std::string numbers(const std::vector<double>& values) { return numbers(values.data(), static_cast<int>(values.size())); }
std::string words(const std::vector<std::string>& values) {
  std::string text = "[";
  for (std::size_t i = 0; i < values.size(); ++i) text += (i ? ", " : "") + quoted(values[i]);
  return text + "]";
}

std::string closure(const ClosureChoice& choice) {
  std::string text = "{ model = " + quoted(choice.model);
  for (const auto& [name, value] : choice.parameters) text += ", " + name + " = " + number(value);
  return text + " }";
}

class Writer {
 public:
  void section(const std::string& name) { out_ << "\n[" << name << "]\n"; }
  void entry(const std::string& name) { out_ << "\n[[" << name << "]]\n"; }
  void key(const std::string& name, const std::string& value) { out_ << name << " = " << value << "\n"; }
  void key(const std::string& name, double value) { key(name, number(value)); }
  void key(const std::string& name, int value) { key(name, std::to_string(value)); }
  void key(const std::string& name, bool value) { key(name, std::string(value ? "true" : "false")); }
  void text(const std::string& name, std::string_view value) { key(name, quoted(std::string(value))); }
  void comment(const std::string& text) { out_ << "# " << text << "\n"; }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

// Only what was given: a contact law reads the properties it needs, and 0 means not given.
void material(Writer& w, const DemMaterial& m) {
  auto given = [&](const char* name, double value) {
    if (value != 0.0) w.key(name, value);
  };
  given("youngs_modulus", m.youngs_modulus);
  given("poisson_ratio", m.poisson_ratio);
  given("normal_stiffness", m.normal_stiffness);
  given("tangential_stiffness", m.tangential_stiffness);
  given("friction_coefficient", m.friction_coefficient);
  given("rolling_friction", m.rolling_friction);
}

std::string walls(const Walls& w) {
  return "{ fluid = " + quoted(std::string(to_string(w.fluid))) + ", solids = " + quoted(std::string(to_string(w.solids))) + " }";
}

}  // namespace

std::string_view to_string(Model v) { return v == Model::tfm ? "tfm" : "cfd-dem"; }
std::string_view to_string(GranularTemperature v) {
  return v == GranularTemperature::none ? "none" : v == GranularTemperature::algebraic ? "algebraic" : "pde";
}
std::string_view to_string(BedState v) { return v == BedState::equilibrium ? "equilibrium" : "as-filled"; }
std::string_view to_string(Slip v) { return v == Slip::no_slip ? "no-slip" : "free-slip"; }
std::string_view to_string(PatchType v) {
  switch (v) {
    case PatchType::wall: return "wall";
    case PatchType::pressure_inflow: return "pressure-inflow";
    case PatchType::velocity_inflow: return "velocity-inflow";
    case PatchType::pressure_outflow: return "pressure-outflow";
  }
  return "";
}
std::string_view to_string(PressureReference v) { return v == PressureReference::excess ? "excess" : "gauge"; }
std::string_view to_string(CoupledPreconditioner v) {
  switch (v) {
    case CoupledPreconditioner::lu: return "lu";
    case CoupledPreconditioner::ilu: return "ilu";
    case CoupledPreconditioner::multigrid: return "multigrid";
  }
  return "?";
}

std::string_view to_string(OuterCoupling v) {
  switch (v) {
    case OuterCoupling::segregated: return "segregated";
    case OuterCoupling::anderson: return "anderson";
    case OuterCoupling::coupled: return "coupled";
  }
  return "";
}

std::string_view to_string(Convection v) {
  switch (v) {
    case Convection::upwind: return "upwind";
    case Convection::superbee: return "superbee";
    case Convection::minmod: return "minmod";
    case Convection::van_leer: return "van-leer";
  }
  return "";
}
std::string_view to_string(VoidFraction v) {
  switch (v) {
    case VoidFraction::centroid: return "centroid";
    case VoidFraction::divided: return "divided";
    case VoidFraction::smooth: return "smooth";
  }
  return "";
}

std::string to_toml(const Scene& s) {
  const int n = s.domain.dimension;
  const bool dem = s.model == Model::cfd_dem;
  Writer w;
  w.text("title", s.title);
  w.text("model", to_string(s.model));

  w.section("domain");
  w.key("dimension", n);
  w.key("origin", numbers(s.domain.origin.data(), n));
  w.key("length", numbers(s.domain.length.data(), n));
  // A centrifuge's scene gives its gravity at 1 g, and the [centrifuge] table multiplies it.
  w.key("gravity", numbers(s.centrifuge.enabled ? s.centrifuge.given_gravity.data() : s.domain.gravity.data(), n));
  std::vector<std::string> periodic;
  for (int a = 0; a < n; ++a)
    if (s.domain.periodic[a]) periodic.emplace_back(axis_names[a]);
  w.key("periodic", words(periodic));

  for (int a = 0; a < n; ++a) {
    w.section(std::string("mesh.") + axis_names[a]);
    std::string zones = "[\n";
    for (const auto& z : s.mesh.axes[a].zones)
      zones += "  { length = " + number(z.length) + ", cells = " + std::to_string(z.cells) + ", grading = " + number(z.grading) + " },\n";
    w.key("zones", zones + "]");
  }

  w.section("fluid");
  w.key("density", s.fluid.density);
  w.key("viscosity", s.centrifuge.enabled ? s.centrifuge.given_viscosity : s.fluid.viscosity);
  if (s.centrifuge.enabled) {
    w.section("centrifuge");
    w.key("g_level", s.centrifuge.g_level);
    w.key("scale_viscosity", s.centrifuge.scale_viscosity);
  }
  for (const auto& p : s.solids) {
    w.entry("solids");
    w.text("name", p.name);
    w.key("diameter", p.diameter);
    w.key("density", p.density);
    w.key("restitution", p.restitution);
    // degrees back from radians, rounded to 12 digits so that 30 prints as 30
    w.key("friction_angle", std::stod(std::to_string(std::round(p.friction_angle * degrees_per_radian * 1e10) / 1e10)));
    // Read by the mixture packing models only (and refused with a constant eps_star).
    if (s.closures.packing.model != "constant") w.key("max_packing", p.max_packing);
    if (p.size_distribution) {
      w.key("size_distribution", "{ sieve_diameters = " + numbers(p.size_distribution->sieve_diameters) +
                                     ", mass_fractions = " + numbers(p.size_distribution->mass_fractions) + " }");
    }
    if (dem) {
      w.section("solids.dem");
      material(w, p.dem);
    }
  }

  const Closures& k = s.closures;
  w.section("closures");
  w.key("drag", closure(k.drag));
  if (dem) {
    w.key("contact", closure(k.contact));
    w.key("rolling_resistance", closure(k.rolling_resistance));
  } else {
    w.key("solids_drag", closure(k.solids_drag));
    w.key("radial_distribution", closure(k.radial_distribution));
    w.key("kinetic_theory", closure(k.kinetic_theory));
    w.text("granular_temperature", to_string(k.granular_temperature));
    w.key("friction", closure(k.friction));
  }
  w.text("packing", k.packing.model);
  if (k.packing.model == "constant") w.key("eps_star", k.eps_star);
  else w.comment("eps_star of the initial bed, from the packing model: " + number(k.eps_star));

  w.section("initial");
  w.text("bed_state", to_string(s.initial.bed_state));
  for (const auto& r : s.initial.regions) {
    w.entry("initial.regions");
    w.text("name", r.name);
    w.key("min", numbers(r.box.min.data(), n));
    w.key("max", numbers(r.box.max.data(), n));
    w.key("eps_s", numbers(r.eps_s));
    if (!r.theta.empty()) w.key("theta", numbers(r.theta));
    w.key("fluid_velocity", numbers(r.fluid_velocity.data(), n));
  }

  w.section("walls");
  w.text("fluid", to_string(s.walls.fluid));
  w.text("solids", to_string(s.walls.solids));
  for (const auto& p : s.patches) {
    w.entry("boundaries");
    w.text("name", p.name);
    w.text("type", to_string(p.type));
    w.text("side", p.side_name());
    int slot = 0;
    for (int a = 0; a < n; ++a) {
      if (a == p.axis) continue;
      const auto& range = slot++ == 0 ? p.range_a : p.range_b;
      w.key(std::string(axis_names[a]) + "_range", numbers(range.data(), 2));
    }
    if (p.type == PatchType::pressure_inflow || p.type == PatchType::pressure_outflow) {
      w.key("pressure", p.pressure);
      w.text("pressure_reference", to_string(p.pressure_reference));
    }
    if (p.type == PatchType::pressure_inflow) {
      w.key("solids_pass", p.solids_pass);
      w.text("pressure_kind", p.total_pressure ? "total" : "static");
    }
    if (p.type == PatchType::velocity_inflow) {
      w.key("velocity", p.velocity);
      w.key("eps_s", numbers(p.eps_s));
    }
    w.key("slip", walls(p.slip));
  }

  w.section("time");
  w.key("end", s.time.end);
  w.key("dt", s.time.dt);
  w.key("dt_min", s.time.dt_min);
  w.key("dt_max", s.time.dt_max);
  w.key("adaptive", s.time.adaptive);

  w.section("numerics");
  w.text("convection", to_string(s.numerics.convection));
  w.text("fraction_convection", to_string(s.numerics.fraction_convection));
  w.key("tolerance", s.numerics.tolerance);
  w.key("linear_tolerance", s.numerics.linear_tolerance);
  w.key("max_outer_iterations", s.numerics.max_outer_iterations);
  w.key("extrapolate_first_iterate", s.numerics.extrapolate_first_iterate);
  w.text("coupling", to_string(s.numerics.coupling));
  if (s.numerics.coupling == OuterCoupling::anderson) w.key("anderson_depth", s.numerics.anderson_depth);
  if (s.numerics.coupling == OuterCoupling::coupled) w.text("coupled_preconditioner", to_string(s.numerics.coupled_preconditioner));
  const std::string closure_factors = "frictional_viscosity = " + number(s.numerics.under_relaxation.frictional_viscosity) +
                                      ", granular_temperature = " + number(s.numerics.under_relaxation.granular_temperature) + " }";
  if (s.numerics.coupling == OuterCoupling::coupled)
    w.key("under_relaxation", "{ " + closure_factors);
  else
    w.key("under_relaxation", "{ pressure = " + number(s.numerics.under_relaxation.pressure) + ", momentum = " +
                                  number(s.numerics.under_relaxation.momentum) + ", solids_fraction = " +
                                  number(s.numerics.under_relaxation.solids_fraction) + ", " + closure_factors);

  w.section("output");
  w.text("directory", s.output.directory.string());
  w.key("fields_every", s.output.fields_every);
  w.key("checkpoint_every", s.output.checkpoint_every);
  w.key("fields", words(s.output.fields));
  for (const auto& p : s.output.probes) {
    w.entry("output.probes");
    w.text("name", p.name);
    w.key("from", numbers(p.from.data(), n));
    w.key("to", numbers(p.to.data(), n));
    w.key("points", p.points);
    w.key("fields", words(p.fields));
    w.key("every", p.every);
  }
  for (const auto& m : s.output.monitors) {
    w.entry("output.monitors");
    w.text("name", m.name);
    w.text("patch", m.patch);
    w.key("every", m.every);
  }

  if (dem) {
    w.section("dem");
    w.key("time_step", s.dem.time_step);
    w.key("time_step_safety", s.dem.time_step_safety);
    w.key("skin", s.dem.skin);
    w.text("void_fraction", to_string(s.dem.void_fraction));
    w.text("grain_shape", s.dem.grains == GrainKind::disc ? "disc" : "sphere");
    if (s.dem.clusters_from > 0.0) w.key("clusters_from", s.dem.clusters_from);
    w.key("substeps", s.dem.substeps);
    w.key("monitor_every", s.dem.monitor_every);
    w.key("energy_budget", s.dem.energy_budget);
    w.key("headroom", s.dem.headroom);
    w.section("dem.wall");
    material(w, s.dem.wall);
    w.section("dem.packing");
    w.text("file", s.dem.packing.file.string());
    w.key("seed", std::to_string(s.dem.packing.seed));
    w.key("insertion_fraction", s.dem.packing.insertion_fraction);
    w.key("friction", s.dem.packing.friction);
    w.key("rest_energy", s.dem.packing.rest_energy);
    w.key("max_time", s.dem.packing.max_time);
    w.text("compaction", s.dem.packing.lid ? "lid" : "none");
    if (s.dem.packing.lid) w.key("lid_speed", s.dem.packing.lid_speed);
    for (const auto& st : s.dem.structures) {
      w.entry("dem.structures");
      w.text("name", st.name);
      w.text("shape", "box-shell");
      w.key("min", numbers(st.box.min.data(), n));
      w.key("max", numbers(st.box.max.data(), n));
      w.key("sphere_diameter", st.sphere_diameter);
      w.key("base_spacing", st.base_spacing);
      w.key("wall_spacing", st.wall_spacing);
      w.key("mass", st.mass);
      if (!st.upstream_patch.empty()) {
        w.section("dem.structures.water_loads");
        w.text("upstream_patch", st.upstream_patch);
      }
    }
    for (const auto& r : s.dem.measurement_regions) {
      w.entry("dem.measurement_regions");
      w.text("name", r.name);
      if (r.radius > 0.0) {
        Vector centre;
        for (int a = 0; a < 3; ++a) centre[a] = 0.5 * (r.box.min[a] + r.box.max[a]);
        w.key("centre", numbers(centre.data(), n));
        w.key("radius", r.radius);
      } else {
        w.key("min", numbers(r.box.min.data(), n));
        w.key("max", numbers(r.box.max.data(), n));
      }
    }
  }
  if (s.protocol.enabled) {
    w.section("protocol");
    const bool ramped = s.protocol.kind == ProtocolKind::ramped_pressure;
    w.text("kind", ramped ? "ramped-pressure" : "stepped-pressure");
    w.text("patch", s.protocol.patch);
    if (ramped) {
      w.key("start_pressure", s.protocol.start_pressure);
      w.key("rate", s.protocol.rate);
      w.key("end_pressure", s.protocol.end_pressure);
      w.key("record_every", s.protocol.record_every);
      w.key("ramp_after", s.protocol.ramp_after);
    } else {
      w.key("pressures", numbers(s.protocol.pressures));
      w.key("hold_min", s.protocol.hold_min);
      w.key("hold_max", s.protocol.hold_max);
      w.key("settled_speed", s.protocol.settled_speed);
      w.key("steady_discharge", s.protocol.steady_discharge);
    }
    w.key("failure_heave", s.protocol.failure_heave);
  }
  return w.str();
}

}  // namespace quicksand::scene

namespace quicksand::scene {
namespace {

// to_toml's text as (key, value) in order: "table.key" per `key = value` line, array tables
// numbered from 1, a value spread over several lines (an inline array) joined into one.
std::vector<std::pair<std::string, std::string>> settings_of(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> settings;
  std::map<std::string, int> array_tables;
  std::string table;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line.front() == '#') continue;
    if (line.starts_with("[[")) {
      const std::string name = line.substr(2, line.find("]]") - 2);
      table = name + "[" + std::to_string(++array_tables[name]) + "]";
    } else if (line.front() == '[') {
      table = line.substr(1, line.find(']') - 1);
    } else if (const std::size_t equals = line.find(" = "); equals != std::string::npos && line.front() != ' ') {
      settings.emplace_back((table.empty() ? "" : table + ".") + line.substr(0, equals), line.substr(equals + 3));
    } else if (!settings.empty()) {
      settings.back().second += " " + line.substr(line.find_first_not_of(' '));
    }
  }
  return settings;
}

}  // namespace

std::vector<std::string> changed_settings(const std::string& before, const std::string& now, const std::vector<std::string>& ignored) {
  const auto old_settings = settings_of(before), new_settings = settings_of(now);
  const std::map<std::string, std::string> old_values(old_settings.begin(), old_settings.end());
  const std::map<std::string, std::string> new_values(new_settings.begin(), new_settings.end());
  auto skipped = [&](const std::string& key) { return std::find(ignored.begin(), ignored.end(), key) != ignored.end(); };
  std::vector<std::string> changes;
  for (const auto& [key, value] : new_settings) {
    if (skipped(key)) continue;
    const auto found = old_values.find(key);
    if (found == old_values.end())
      changes.push_back(key + " = (none) before, " + value + " now");
    else if (found->second != value)
      changes.push_back(key + " = " + found->second + " before, " + value + " now");
  }
  for (const auto& [key, value] : old_settings)
    if (!skipped(key) && !new_values.contains(key)) changes.push_back(key + " = " + value + " before, (none) now");
  return changes;
}

}  // namespace quicksand::scene
