#pragma once
// ZYX Euler angles in the paper's order eta = [theta phi psi] (pitch, roll, yaw) and their rates.
//   R = Rz(psi) Ry(theta) Rx(phi)
//   phi'   = p + (q sin phi + r cos phi) tan theta
//   theta' = q cos phi - r sin phi
//   psi'   = (q sin phi + r cos phi) / cos theta
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hilbench::controller {

Eigen::Vector3d euler_paper_from_quaternion(const Eigen::Quaterniond& q_world_from_body);
Eigen::Vector3d euler_rates_paper(const Eigen::Vector3d& euler_paper_rad,
                                  const Eigen::Vector3d& omega_body_rad_s);
Eigen::Quaterniond quaternion_from_euler_paper(const Eigen::Vector3d& euler_paper_rad);

}  // namespace hilbench::controller
