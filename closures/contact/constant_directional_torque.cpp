// Rolling resistance: constant directional torque (the LIGGGHTS `cdt` model).
//
// Ai, J., Chen, J.-F., Rotter, J. M. & Ooi, J. Y. (2011). Assessment of rolling resistance models
// in discrete element simulations. Powder Technol. 206, 269-282. doi:10.1016/j.powtec.2010.09.030
// (the directional constant torque model); seed 003 eq. 5.
//
// The torque on sphere i opposes w_rel = w_i - w_j (sphere j receives the opposite). Its
// magnitude does not fall to zero with w_rel, so at rest it flips sign every step; below
// |w_rel| = w_min it is switched off.
#include <cmath>

#include "quicksand/closures/contact.hpp"
#include "quicksand/closures/contact_kernels.hpp"

namespace quicksand::closures {

Eigen::Vector3d rolling_resistance_torque(const Eigen::Vector3d& w_rel, double mu_r, double r_eff,
                                          double normal_force, double w_min) {
  // The equation, written once, is in the inline kernel the DEM's contact loop calls.
  return rolling_resistance_torque_kernel(w_rel, mu_r, r_eff, normal_force, w_min);
}

Outputs evaluate_rolling_resistance(const ArgumentValues& in, const ParameterValues&) {
  const auto& w = list(in, "w_rel");
  const Eigen::Vector3d torque = rolling_resistance_torque(Eigen::Vector3d(w[0], w[1], w[2]), scalar(in, "mu_r"),
                                                           scalar(in, "r_eff"), scalar(in, "F_n"), scalar(in, "w_min"));
  return {{"M_r", "N m", {torque.x(), torque.y(), torque.z()}}};
}

}  // namespace quicksand::closures
