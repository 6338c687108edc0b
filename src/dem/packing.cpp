#include "quicksand/dem/packing.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace quicksand::dem {

namespace {

// Place the grains of `diameters`, largest first (a random sequential packing jams later so).
// Discs go in the region's mid-plane across y, their slab.
Particles place_randomly(const Domain& domain, const InsertionRegion& region, std::vector<double> diameters,
                         double largest_diameter, const GrainShape& shape, double density, int material, Random& random,
                         int attempts) {
  const Vector3 extent = region.high - region.low;
  std::sort(diameters.rbegin(), diameters.rend());

  // Along a periodic axis that the region spans, centres go anywhere and distances wrap.
  std::array<bool, 3> wraps{};
  for (int a = 0; a < 3; ++a)
    wraps[a] = domain.periodic[a] && std::abs(extent[a] - domain.length[a]) <= 1e-12 * domain.length[a];

  // A hash of cells one largest diameter wide: a new sphere can only overlap spheres in its own
  // or the 26 next cells.
  const double cell = largest_diameter;
  std::array<long, 3> cells;
  for (int a = 0; a < 3; ++a) cells[a] = std::max(1L, static_cast<long>(std::floor(extent[a] / cell)));
  const auto cell_coordinate = [&](const Vector3& x, int a) {
    return std::clamp(static_cast<long>(std::floor((x[a] - region.low[a]) / extent[a] * static_cast<double>(cells[a]))), 0L, cells[a] - 1);
  };
  std::unordered_map<long, std::vector<std::uint32_t>> grid;
  const auto key = [&](long i, long j, long k) { return i + cells[0] * (j + cells[1] * k); };

  Particles particles;
  for (std::size_t n = 0; n < diameters.size(); ++n) {
    const double r = 0.5 * diameters[n];
    bool placed = false;
    for (int attempt = 0; attempt < attempts && !placed; ++attempt) {
      Vector3 x;
      for (int a = 0; a < 3; ++a) {
        if (a == 1 && shape.is_disc()) {
          x[a] = 0.5 * (region.low[a] + region.high[a]);
          continue;
        }
        const double margin = wraps[a] ? 0.0 : r;
        if (extent[a] < 2.0 * margin) throw std::runtime_error("insertion: a sphere is wider than the region");
        x[a] = random.uniform(region.low[a] + margin, region.high[a] - margin);
      }
      bool free = true;
      const long ci = cell_coordinate(x, 0), cj = cell_coordinate(x, 1), ck = cell_coordinate(x, 2);
      for (long dk = -1; dk <= 1 && free; ++dk)
        for (long dj = -1; dj <= 1 && free; ++dj)
          for (long di = -1; di <= 1 && free; ++di) {
            std::array<long, 3> c{ci + di, cj + dj, ck + dk};
            bool outside = false;
            for (int a = 0; a < 3; ++a) {
              if (c[a] >= 0 && c[a] < cells[a]) continue;
              if (wraps[a]) c[a] = (c[a] + cells[a]) % cells[a];
              else outside = true;
            }
            // With fewer than three cells along an axis, two offsets name the same cell: a repeat
            // check is harmless.
            if (outside) continue;
            const auto found = grid.find(key(c[0], c[1], c[2]));
            if (found == grid.end()) continue;
            for (std::uint32_t other : found->second) {
              const double reach = r + particles.radius[other];
              if (domain.minimum_image(x, particles.position[other]).squaredNorm() < reach * reach) {
                free = false;
                break;
              }
            }
          }
      if (!free) continue;
      grid[key(ci, cj, ck)].push_back(static_cast<std::uint32_t>(particles.size()));
      particles.add_grain(shape, x, r, density, material);
      placed = true;
    }
    if (!placed)
      throw std::runtime_error("insertion: sphere " + std::to_string(n + 1) + " of " + std::to_string(diameters.size()) +
                               " found no free place in " + std::to_string(attempts) +
                               " tries; ask for a lower solids fraction or a taller region");
  }
  return particles;
}

}  // namespace

Particles insert_random(const Domain& domain, const InsertionRegion& region, const SizeSampler& sizes, double density,
                        int material, double solids_fraction, std::uint64_t seed, int attempts) {
  if (!(solids_fraction > 0.0 && solids_fraction < 1.0)) throw std::invalid_argument("insertion: solids fraction outside (0, 1)");
  const Vector3 extent = region.high - region.low;
  if (!(extent.minCoeff() > 0.0)) throw std::invalid_argument("insertion: empty region");
  if (sizes.shape().is_disc() && std::abs(extent[1] - sizes.shape().thickness) > 1e-12 * sizes.shape().thickness)
    throw std::invalid_argument("insertion: discs fill their slab, so the region's y extent must be their thickness");
  Random random(seed);
  // The diameters first, until the target volume is reached.
  const double target = solids_fraction * extent.prod();
  std::vector<double> diameters;
  for (double volume = 0.0; volume < target;) {
    const double d = sizes.draw_diameter(random);
    diameters.push_back(d);
    volume += sizes.solid_volume(d);
  }
  return place_randomly(domain, region, std::move(diameters), sizes.largest_diameter(), sizes.shape(), density, material, random,
                        attempts);
}

Particles insert_random_count(const Domain& domain, const InsertionRegion& region, const SizeSampler& sizes, double density,
                              int material, std::size_t count, std::uint64_t seed, int attempts) {
  const Vector3 extent = region.high - region.low;
  if (!(extent.minCoeff() > 0.0)) throw std::invalid_argument("insertion: empty region");
  Random random(seed);
  std::vector<double> diameters(count);
  for (double& d : diameters) d = sizes.draw_diameter(random);
  return place_randomly(domain, region, std::move(diameters), sizes.largest_diameter(), sizes.shape(), density, material, random,
                        attempts);
}

bool settle(DemEngine& engine, double kinetic_energy, double max_time, int check_every, double min_time) {
  const double start = engine.time(), end = start + max_time;
  while (engine.time() < end) {
    engine.run(check_every);
    if (engine.time() - start < min_time) continue;
    if (engine.translational_kinetic_energy() + engine.rotational_kinetic_energy() < kinetic_energy) return true;
  }
  return false;
}

namespace {

constexpr const char* packing_header = "# quicksand DEM packing 3";
constexpr const char* packing_header_v2 = "# quicksand DEM packing 2";
constexpr const char* packing_header_v1 = "# quicksand DEM packing 1";
constexpr const char* made_from_prefix = "# made from: ";

void write_number(std::string& line, double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  line.append(buffer, result.ptr);
  line.push_back(' ');
}

// Reads a packing file, line by line, with the line number for its messages.
class PackingReader {
 public:
  explicit PackingReader(const std::filesystem::path& file) : file_(file), in_(file) {
    if (!in_) throw std::runtime_error("cannot read the packing file " + file.string());
    next_line();
    if (line_ == packing_header) version_ = 3;
    else if (line_ == packing_header_v2) version_ = 2;
    else if (line_ == packing_header_v1) version_ = 1;
    else throw fail("not a quicksand DEM packing (the first line should be \"" + std::string(packing_header) + "\")");
    next_line();
    if (version_ >= 2) {
      if (line_.rfind(made_from_prefix, 0) != 0) throw fail(std::string("expected \"") + made_from_prefix + "...\"");
      made_from_ = line_.substr(std::string(made_from_prefix).size());
      next_line();  // the column names
    }
  }
  const std::string& made_from() const { return made_from_; }
  int version() const { return version_; }
  std::runtime_error fail(const std::string& problem) const {
    return std::runtime_error(file_.string() + ":" + std::to_string(line_number_) + ": " + problem);
  }
  bool next_line() {
    if (!std::getline(in_, line_)) return false;
    ++line_number_;
    at_ = line_.data();
    end_ = line_.data() + line_.size();
    return true;
  }
  std::size_t count(const char* what) {
    if (!next_line()) throw fail(std::string("the file ends before the ") + what + " count");
    std::size_t n = 0;
    if (std::from_chars(at_, end_, n).ec != std::errc{}) throw fail(std::string("expected the ") + what + " count");
    return n;
  }
  template <class T>
  T read(const char* what) {
    while (at_ < end_ && *at_ == ' ') ++at_;
    T value{};
    const auto r = std::from_chars(at_, end_, value);
    if (r.ec != std::errc{}) throw fail(std::string("expected ") + what);
    at_ = r.ptr;
    return value;
  }
  void skip_comment() { next_line(); }

 private:
  std::filesystem::path file_;
  std::ifstream in_;
  std::string line_;
  int line_number_ = 0;
  int version_ = 0;
  std::string made_from_;
  const char* at_ = nullptr;
  const char* end_ = nullptr;
};

Particles read_spheres(PackingReader& in) {
  const std::size_t count = in.count("sphere");
  Particles p;
  for (std::size_t n = 0; n < count; ++n) {
    if (!in.next_line()) throw in.fail("the file ends after " + std::to_string(n) + " of " + std::to_string(count) + " spheres");
    const auto id = in.read<std::int64_t>("an id");
    const int material = in.read<int>("a material index");
    double v[12];
    for (double& x : v) x = in.read<double>("12 numbers after the id and material");
    p.id.push_back(id);
    p.material.push_back(material);
    p.radius.push_back(v[0]);
    p.mass.push_back(v[1]);
    p.inertia.push_back(v[2]);
    p.position.emplace_back(v[3], v[4], v[5]);
    p.velocity.emplace_back(v[6], v[7], v[8]);
    p.angular_velocity.emplace_back(v[9], v[10], v[11]);
    p.force.push_back(Vector3::Zero());
    p.torque.push_back(Vector3::Zero());
  }
  return p;
}

}  // namespace

void save_packing(const std::filesystem::path& file, const Particles& p, const ContactHistory& history, const std::string& made_from,
                  const std::vector<Clump>& clumps) {
  if (made_from.find('\n') != std::string::npos) throw std::invalid_argument("save_packing: the provenance must be one line");
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write the packing file " + file.string());
  out << packing_header << "\n" << made_from_prefix << made_from << "\n# id material radius[m] mass[kg] inertia[kg m2] x y z[m] vx vy vz[m/s] wx wy wz[rad/s]\n"
      << p.size() << "\n";
  std::string line;
  for (std::size_t i = 0; i < p.size(); ++i) {
    line = std::to_string(p.id[i]) + " " + std::to_string(p.material[i]) + " ";
    for (double v : {p.radius[i], p.mass[i], p.inertia[i]}) write_number(line, v);
    for (const Vector3* v : {&p.position[i], &p.velocity[i], &p.angular_velocity[i]})
      for (int a = 0; a < 3; ++a) write_number(line, (*v)[a]);
    line.back() = '\n';
    out << line;
  }
  out << "# contacts: id_first id_second xi_x xi_y xi_z[m]\n" << history.pairs.size() << "\n";
  for (const ContactHistory::PairSpring& c : history.pairs) {
    line = std::to_string(c.first) + " " + std::to_string(c.second) + " ";
    for (int a = 0; a < 3; ++a) write_number(line, c.spring[a]);
    line.back() = '\n';
    out << line;
  }
  out << "# wall contacts: id wall xi_x xi_y xi_z[m]\n" << history.walls.size() << "\n";
  for (const ContactHistory::WallSpring& c : history.walls) {
    line = std::to_string(c.sphere) + " " + std::to_string(c.wall) + " ";
    for (int a = 0; a < 3; ++a) write_number(line, c.spring[a]);
    line.back() = '\n';
    out << line;
  }
  out << "# clumps: members id...\n" << clumps.size() << "\n";
  for (const Clump& clump : clumps) {
    if (clump.mass_properties) throw std::invalid_argument("save_packing: a clump with given mass properties cannot be kept in a packing file");
    line = std::to_string(clump.members.size());
    for (std::size_t i : clump.members) {
      if (i >= p.size()) throw std::invalid_argument("save_packing: a clump names sphere " + std::to_string(i) + " of " + std::to_string(p.size()));
      line += " " + std::to_string(p.id[i]);
    }
    out << line << "\n";
  }
  if (!out) throw std::runtime_error("writing the packing file " + file.string() + " failed");
}

PackingFile read_packing_file(const std::filesystem::path& file) {
  PackingReader in(file);
  PackingFile result;
  result.made_from = in.made_from();
  result.particles = read_spheres(in);
  if (in.version() < 2) return result;
  ContactHistory& history = result.history;
  in.skip_comment();
  const std::size_t pairs = in.count("contact");
  for (std::size_t n = 0; n < pairs; ++n) {
    if (!in.next_line()) throw in.fail("the file ends after " + std::to_string(n) + " of " + std::to_string(pairs) + " contacts");
    ContactHistory::PairSpring c;
    c.first = in.read<std::int64_t>("two sphere ids");
    c.second = in.read<std::int64_t>("two sphere ids");
    for (int a = 0; a < 3; ++a) c.spring[a] = in.read<double>("3 spring components");
    history.pairs.push_back(c);
  }
  in.skip_comment();
  const std::size_t walls = in.count("wall contact");
  for (std::size_t n = 0; n < walls; ++n) {
    if (!in.next_line()) throw in.fail("the file ends after " + std::to_string(n) + " of " + std::to_string(walls) + " wall contacts");
    ContactHistory::WallSpring c;
    c.sphere = in.read<std::int64_t>("a sphere id");
    c.wall = in.read<int>("a wall index");
    for (int a = 0; a < 3; ++a) c.spring[a] = in.read<double>("3 spring components");
    history.walls.push_back(c);
  }
  if (in.version() < 3) return result;
  std::unordered_map<std::int64_t, std::size_t> index_of_id;
  for (std::size_t i = 0; i < result.particles.size(); ++i) index_of_id[result.particles.id[i]] = i;
  std::vector<bool> taken(result.particles.size(), false);
  in.skip_comment();
  const std::size_t clumps = in.count("clump");
  for (std::size_t n = 0; n < clumps; ++n) {
    if (!in.next_line()) throw in.fail("the file ends after " + std::to_string(n) + " of " + std::to_string(clumps) + " clumps");
    const auto members = in.read<std::size_t>("a member count");
    if (members == 0) throw in.fail("a clump without members");
    Clump clump;
    for (std::size_t k = 0; k < members; ++k) {
      const auto id = in.read<std::int64_t>(("the " + std::to_string(members) + " members' ids").c_str());
      const auto found = index_of_id.find(id);
      if (found == index_of_id.end()) throw in.fail("a clump names sphere id " + std::to_string(id) + ", which the file does not hold");
      if (taken[found->second]) throw in.fail("sphere id " + std::to_string(id) + " is a member of two clumps");
      taken[found->second] = true;
      clump.members.push_back(found->second);
    }
    result.clumps.push_back(std::move(clump));
  }
  return result;
}

Particles load_packing(const std::filesystem::path& file) { return read_packing_file(file).particles; }

ContactHistory load_contact_history(const std::filesystem::path& file) { return read_packing_file(file).history; }

}  // namespace quicksand::dem
