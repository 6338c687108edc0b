#pragma once
// The spheres of a scene's rigid structure ([[dem.structures]], scene.hpp): seed 002's hydraulic
// structure, a box of clumped spheres whose base is dense and rough and whose four side walls are
// one sphere thick (El Shamy & Aydin 2008, J. Geotech. Geoenviron. Eng. 134, 1385, "Modeling
// Hydraulic Structure"). Pure geometry; the packing sets it on the bed (from_scene.cpp).
#include <vector>

#include "quicksand/dem/particles.hpp"
#include "quicksand/scene/scene.hpp"

namespace quicksand::dem {

struct StructureSpheres {
  std::vector<Vector3> centres;  // [m]
  double radius = 0;             // [m]
  double density = 0;            // [kg/m3]: the spheres' masses sum to the structure's mass
  // The spacings taken, each the given one or less so that the outermost spheres touch the box's
  // faces: the base's along x and y, the walls' along x, along y and up [m].
  double base_spacing_x = 0, base_spacing_y = 0;
  double wall_spacing_x = 0, wall_spacing_y = 0, wall_spacing_z = 0;
  // The base is centres[0 .. base_columns * base_rows), x fastest: its corners are 0,
  // base_columns - 1 and (base_rows - 1) * base_columns. x_face[k] is -1 for a wall sphere of the
  // x-min face, +1 for one of the x-max face, 0 for the others (a corner sphere, on two faces,
  // counts in the x faces).
  std::size_t base_columns = 0, base_rows = 0;
  std::vector<signed char> x_face;
  std::size_t base_count() const { return base_columns * base_rows; }
};

// The box-shell of `structure`: the base, one layer of spheres at the box's bottom on a grid of
// (n_x + 1) x (n_y + 1) centres, n_a = ceil((L_a - d) / base_spacing) intervals filling L_a - d
// evenly; above it m_z = ceil((L_z - d) / wall_spacing) layers of the four walls, each the ring of
// a (m_x + 1) x (m_y + 1) grid with m_a = ceil((L_a - d) / wall_spacing), 2 (m_x + m_y) spheres
// (one where a side is a single sphere wide). Seed 002's structure (0.05 x 0.05 x 0.065 m, d = 2
// mm, spacings one radius and one diameter) has 49 x 49 + 32 x 96 = 5,473 spheres here; the
// seed's own count, 5,764, centres its outer spheres on the box's faces.
StructureSpheres box_shell(const scene::Structure& structure);

// Whether a sphere (centre x, radius r) reaches into the box: its distance from the box is below r.
bool reaches_into(const scene::Box& box, const Vector3& x, double r);

}  // namespace quicksand::dem
