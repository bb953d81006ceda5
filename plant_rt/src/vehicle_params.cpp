// Hex-X rotor geometry (docs/CONVENTIONS.md): rotor k at azimuth a_k = 30 deg + 60 deg k from body
// +x towards body +y, r_k = L [cos a_k, sin a_k, 0]; even rotors spin CCW seen from above.
#include "hilbench/plant/vehicle_params.hpp"

#include <cmath>
#include <numbers>

namespace hilbench::plant {

Eigen::Vector3d rotor_position_m(const VehicleParams& vehicle, int rotor_index) {
  const double azimuth_rad = std::numbers::pi / 6.0 + rotor_index * std::numbers::pi / 3.0;
  return {vehicle.arm_length_m * std::cos(azimuth_rad),
          vehicle.arm_length_m * std::sin(azimuth_rad), 0.0};
}

int rotor_yaw_sign(int rotor_index) { return rotor_index % 2 == 0 ? 1 : -1; }

}  // namespace hilbench::plant
