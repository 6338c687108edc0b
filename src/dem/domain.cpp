#include "quicksand/dem/domain.hpp"

#include <cmath>

namespace quicksand::dem {

Vector3 Domain::wrap(Vector3 x) const {
  for (int a = 0; a < 3; ++a) {
    if (!periodic[a]) continue;
    x[a] -= length[a] * std::floor((x[a] - origin[a]) / length[a]);
    // floor can leave x exactly at the upper face by round-off.
    if (x[a] >= origin[a] + length[a]) x[a] = origin[a];
  }
  return x;
}

Vector3 Domain::minimum_image(const Vector3& x_i, const Vector3& x_j) const {
  Vector3 d = x_j - x_i;
  for (int a = 0; a < 3; ++a)
    if (periodic[a]) d[a] -= length[a] * std::round(d[a] / length[a]);
  return d;
}

}  // namespace quicksand::dem
