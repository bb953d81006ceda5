// ZYX Euler angles, R = Rz(psi) Ry(theta) Rx(phi), in the paper's order [theta phi psi]:
//   R(2,0) = -sin theta,  R(2,1) = cos theta sin phi,  R(2,2) = cos theta cos phi,
//   R(1,0) = sin psi cos theta,  R(0,0) = cos psi cos theta.
// Rates from body rates [p q r]:
//   phi'   = p + (q sin phi + r cos phi) tan theta
//   theta' = q cos phi - r sin phi
//   psi'   = (q sin phi + r cos phi) / cos theta        (singular at theta = +/-90 deg)
#include <algorithm>
#include <cmath>

#include "hilbench/plant/hexarotor_plant.hpp"

namespace hilbench::plant {

Eigen::Vector3d euler_paper_rad(const Eigen::Quaterniond& q_world_from_body) {
  const Eigen::Matrix3d r = q_world_from_body.normalized().toRotationMatrix();
  const double theta = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double phi = std::atan2(r(2, 1), r(2, 2));
  const double psi = std::atan2(r(1, 0), r(0, 0));
  return {theta, phi, psi};
}

Eigen::Vector3d euler_rates_paper_rad_s(const Eigen::Quaterniond& q_world_from_body,
                                        const Eigen::Vector3d& omega_body_rad_s) {
  const Eigen::Vector3d euler = euler_paper_rad(q_world_from_body);
  const double theta = euler(0);
  const double phi = euler(1);
  const double p = omega_body_rad_s.x();
  const double q = omega_body_rad_s.y();
  const double r = omega_body_rad_s.z();
  const double s = q * std::sin(phi) + r * std::cos(phi);
  return {q * std::cos(phi) - r * std::sin(phi), p + s * std::tan(theta), s / std::cos(theta)};
}

}  // namespace hilbench::plant
