#pragma once
// Paper order [pitch, roll, yaw] <-> body order [x, y, z] = [roll, pitch, yaw] (the swap of the
// first two components is its own inverse). Private to the plant library, which must not depend
// on the controller library's identical helpers.
#include <Eigen/Core>

namespace hilbench::plant::detail {

inline Eigen::Vector3d body_from_paper(const Eigen::Vector3d& paper) {
  return {paper.y(), paper.x(), paper.z()};
}

}  // namespace hilbench::plant::detail
