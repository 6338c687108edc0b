#pragma once
// Particles and fluid cells in unresolved CFD-DEM: which cells each sphere's volume belongs to.
//
// A sphere's volume is shared among fluid cells, either all of it to the cell that holds its
// centre (the centroid method: cheap, but the cell's solid fraction jumps as a sphere crosses a
// face), or divided among the cells its volume overlaps: by a fixed set of sample points of
// equal volume inside the sphere, each counted in the cell that holds it (the divided method, as
// CFDEM's divided void fraction does: a cell's fraction still moves in steps of a hundredth of a
// sphere as the points cross a face), or by the exact volume of the sphere between each pair of
// a cell's faces along each axis, the shares the product over the three axes (the smooth method:
// continuous in the sphere's position, exact where one face cuts the sphere, the product an
// approximation where two or three do; a disc's by its area along x and z, the same way). The same shares then carry every per-particle quantity to
// the cells (solids volume, momentum, drag coefficient) and bring cell values back to the
// particles, so what the fluid receives and what the particles feel are each other's transpose:
// the fluid's drag reaction is minus the sum of the particles' drags to round-off.
//
// Pure geometry over the scene's mesh: no PETSc. Cells are numbered naturally over the interior
// cells (x fastest, then y, then z).
#include <array>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "quicksand/scene/scene.hpp"

namespace quicksand::coupling {

// The fluid cells by their faces along each axis.
class CellLayout {
 public:
  CellLayout(const scene::Mesh& mesh, const std::array<bool, 3>& periodic);
  std::size_t cell_count() const { return count_; }
  std::size_t cells(int axis) const { return nodes_[static_cast<std::size_t>(axis)].size() - 1; }
  // The cell holding point x. A point beyond a periodic side wraps; one beyond a wall counts in
  // the cell next to the wall (a sphere pressed into a wall keeps its whole volume in the box).
  std::size_t cell_of(const std::array<double, 3>& x) const;
  double volume(std::size_t cell) const;

  // Where a sphere of radius r centred at x lies along one axis, in the centre's own coordinate
  // (wrapped into a periodic box): its centre's cell and that cell's faces, the cells beyond them
  // (as cell_of counts a point beyond a wall or a periodic side), and whether the sphere stays
  // within those three cells. Then a point q of the sphere lies in `below` for q < low_face, in
  // `above` for q >= high_face and in `home` otherwise: what cell_of gives, without a search.
  struct AxisSpan {
    double centre, low_face, high_face;
    std::size_t home, below, above;
    bool within_neighbours;
  };
  AxisSpan span_along(int axis, double x, double r) const;
  std::size_t index(std::size_t i, std::size_t j, std::size_t k) const { return (k * cells(1) + j) * cells(0) + i; }
  // The share of a sphere of radius r centred at x (along one axis) in each cell along that axis
  // it reaches: the sphere's volume between the cell's two faces over its whole volume (a part
  // beyond a wall counts in the cell next to it, one beyond a periodic side in the other end's
  // cell). Replaces `out`'s contents; the shares sum to 1.
  // For a disc (its axis along y) along x or z, the disc's area between the faces instead.
  void axis_shares(int axis, double x, double r, std::vector<std::pair<std::size_t, double>>& out, bool disc = false) const;

 private:
  std::size_t index_along(int axis, double x) const;
  std::array<std::vector<double>, 3> nodes_;
  std::array<bool, 3> periodic_{};
  std::size_t count_ = 0;
};

// Centres and radii of the spheres, one array each [m] (the DEM's own arrays, viewed).
struct Spheres {
  std::span<const Eigen::Vector3d> centre;
  std::span<const double> radius;
  std::span<const int> material = {};  // each sphere's material index, where kept_out asks for it
  std::size_t size() const { return radius.size(); }
};

class ParticleCells {
 public:
  // The sample points of the divided method, as offsets in a unit sphere, each standing for the
  // same share of the volume: equal-volume shells, each with the same number of directions.
  static constexpr int divided_shells = 5;
  static constexpr int divided_directions = 20;
  static const std::vector<std::array<double, 3>>& divided_points();

  // Work out every sphere's cells and shares (their sum is 1 for each sphere). A sphere whose
  // centre is above `roof` (the mesh's top where the DEM has headroom above it) has none: the
  // fluid does not see it, and it feels no fluid.
  // So has a sphere of a material that `kept_out` (by material index, where it is not empty) marks:
  // a structure the fluid meets only through its water loads.
  // Discs (`discs`) take the smooth method's shares from their area along x and z.
  void update(const CellLayout& layout, const Spheres& spheres, scene::VoidFraction method,
              double roof = std::numeric_limits<double>::infinity(), const std::vector<bool>& kept_out = {}, bool discs = false);
  // Whether particle i has cells (is in the fluid).
  bool in_fluid(std::size_t particle) const { return first_[particle + 1] > first_[particle]; }

  // per_cell[c] += sum over particles i of share(i, c) * per_particle[i].
  void deposit(std::span<const double> per_particle, std::span<double> per_cell) const;
  // The share-weighted mean of a cell field over particle i's cells.
  double gather(std::size_t particle, std::span<const double> per_cell) const;

  // Particle i's cells and shares: entries first_[i] .. first_[i+1]-1.
  std::span<const std::size_t> cells_of(std::size_t particle) const {
    return {cell_.data() + first_[particle], first_[particle + 1] - first_[particle]};
  }
  std::span<const double> shares_of(std::size_t particle) const {
    return {share_.data() + first_[particle], first_[particle + 1] - first_[particle]};
  }

 private:
  std::vector<std::size_t> first_, cell_;
  std::vector<double> share_;
  std::array<std::vector<std::pair<std::size_t, double>>, 3> axis_shares_;  // the smooth method's, kept between spheres
};

// The fraction of a sphere's volume below a plane at s radii from its centre (s in [-1, 1]): the
// spherical cap's (1 + s)^2 (2 - s) / 4, 0 below the sphere and 1 above it.
double sphere_fraction_below(double s);
// The fraction of a disc's area below a line at s radii from its centre: the circular segment's
// (asin s + s sqrt(1 - s^2) + pi/2) / pi, 0 below the disc and 1 above it.
double disc_fraction_below(double s);

// Fluid cells against particles: unresolved CFD-DEM averages over cells that hold several
// particles, and the papers keep cells at least 2-4 particle diameters wide (below that, a
// cell's fraction swings as single particles cross its faces).
struct CellSizeCheck {
  double smallest_cell = 0;     // the narrowest cell width over the axes that have cells [m]
  double largest_diameter = 0;  // over the solid phases (the top sieve of a size distribution) [m]
  double ratio() const { return smallest_cell / largest_diameter; }
  static constexpr double least_ratio = 2.0;
  // The warning for a scene whose ratio is below least_ratio; empty otherwise.
  std::string warning(const std::string& file) const;
};
CellSizeCheck check_cell_size(const scene::Scene& scene);

}  // namespace quicksand::coupling
