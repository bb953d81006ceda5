#include "hilbench/controller/euler.hpp"

#include <algorithm>
#include <cmath>

namespace hilbench::controller {

Eigen::Vector3d euler_paper_from_quaternion(const Eigen::Quaterniond& q_world_from_body) {
  const Eigen::Matrix3d r = q_world_from_body.toRotationMatrix();
  // R(2,0) = -sin(theta); clamp so that rounding at +/-90 deg pitch does not produce NaN.
  const double pitch_rad = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll_rad = std::atan2(r(2, 1), r(2, 2));
  const double yaw_rad = std::atan2(r(1, 0), r(0, 0));
  return {pitch_rad, roll_rad, yaw_rad};
}

Eigen::Vector3d euler_rates_paper(const Eigen::Vector3d& euler_paper_rad,
                                  const Eigen::Vector3d& omega_body_rad_s) {
  const double pitch = euler_paper_rad[0];
  const double roll = euler_paper_rad[1];
  const double p = omega_body_rad_s.x();
  const double q = omega_body_rad_s.y();
  const double r = omega_body_rad_s.z();
  const double cos_pitch = std::cos(pitch);
  const double sin_roll = std::sin(roll);
  const double cos_roll = std::cos(roll);
  const double off_axis = q * sin_roll + r * cos_roll;
  // Singular at pitch = +/-90 deg; keep the division finite so the hot path never yields inf.
  const double safe_cos_pitch = std::copysign(std::max(std::abs(cos_pitch), 1e-6), cos_pitch);
  return {q * cos_roll - r * sin_roll, p + off_axis * std::sin(pitch) / safe_cos_pitch,
          off_axis / safe_cos_pitch};
}

Eigen::Quaterniond quaternion_from_euler_paper(const Eigen::Vector3d& euler_paper_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(euler_paper_rad[2], Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(euler_paper_rad[0], Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(euler_paper_rad[1], Eigen::Vector3d::UnitX()));
}

}  // namespace hilbench::controller
