#pragma once
// Axis ordering helpers. Per-axis controller vectors use the paper's order
// eta = [theta phi psi] = [pitch, roll, yaw]; body-frame vectors use [x y z] = [roll, pitch, yaw].
#include <Eigen/Core>
#include <array>
#include <string_view>

namespace hilbench::controller {

inline constexpr int kPitch = 0;
inline constexpr int kRoll = 1;
inline constexpr int kYaw = 2;
inline constexpr std::array<std::string_view, 3> kAxisNames = {"pitch", "roll", "yaw"};

/// Paper order [pitch, roll, yaw] from body order [x, y, z] = [roll, pitch, yaw].
inline Eigen::Vector3d paper_from_body(const Eigen::Vector3d& body_xyz) {
  return {body_xyz.y(), body_xyz.x(), body_xyz.z()};
}
/// Body order [x, y, z] from paper order [pitch, roll, yaw] (the swap is its own inverse).
inline Eigen::Vector3d body_from_paper(const Eigen::Vector3d& paper) {
  return {paper.y(), paper.x(), paper.z()};
}

}  // namespace hilbench::controller
