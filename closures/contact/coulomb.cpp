// Coulomb slider on a tangential spring with history.
//
// Cundall, P. A. & Strack, O. D. L. (1979). A discrete numerical model for granular assemblies.
// Geotechnique 29(1), 47-65. doi:10.1680/geot.1979.29.1.47
//
// One step of the tangential contact: the stored spring xi is first brought into the current
// tangent plane by removing its component along the current normal and restoring its length (the
// LAMMPS/LIGGGHTS treatment of the shear history), then grows by v_t dt; the trial force
// -k_t xi - c_t v_t is kept while it is within mu F_n (sticking). Beyond, the force is scaled back
// to mu F_n along the trial direction and the spring, where longer, to k_t |xi| = mu F_n (sliding;
// a spring the dashpot's part carried past the limit is not stretched, which would create
// energy). A spring that
// lies along the new normal (the normal turned by 90 degrees in one step) has no tangential direction
// left to keep and is dropped.
#include <cmath>
#include <stdexcept>
#include <string>

#include "quicksand/closures/contact.hpp"
#include "quicksand/closures/contact_kernels.hpp"
#include "quicksand/closures/registry.hpp"

namespace quicksand::closures {

TangentialContact coulomb_tangential(const Eigen::Vector3d& spring, const Eigen::Vector3d& normal,
                                     const Eigen::Vector3d& v_t, double k_t, double c_t, double mu,
                                     double normal_force, double dt) {
  // The equations, written once, are in the inline kernel the DEM's contact loop calls.
  return coulomb_tangential_kernel(spring, normal, v_t, k_t, c_t, mu, normal_force, dt);
}

Outputs evaluate_coulomb_tangential(const ArgumentValues& in, const ParameterValues&) {
  const auto vector = [&](std::string_view name) {
    const auto& values = list(in, name);
    return Eigen::Vector3d(values[0], values[1], values[2]);
  };
  Eigen::Vector3d normal = vector("n");
  const double length = normal.norm();
  // Accept a normal typed to a few digits (0.7071, 0, 0.7071) and make it exact.
  if (!(std::abs(length - 1.0) <= 1e-3))
    throw ArgumentError("n", "length " + std::to_string(length), "not a unit vector", "a vector of length 1");
  normal /= length;
  const TangentialContact contact =
      coulomb_tangential(vector("xi"), normal, vector("v_t"), scalar(in, "k_t"), scalar(in, "c_t"),
                         scalar(in, "mu"), scalar(in, "F_n"), scalar(in, "dt"));
  return {{"F_t", "N", {contact.force.x(), contact.force.y(), contact.force.z()}},
          {"xi", "m", {contact.spring.x(), contact.spring.y(), contact.spring.z()}},
          {"sliding", "-", {contact.sliding ? 1.0 : 0.0}}};
}

}  // namespace quicksand::closures
