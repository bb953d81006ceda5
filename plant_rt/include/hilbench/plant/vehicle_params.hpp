#pragma once
// Physical parameters of the hexarotor (see docs/CONVENTIONS.md for frames and signs).
#include <Eigen/Core>
#include <array>

namespace hilbench::plant {

inline constexpr int kRotorCount = 6;
inline constexpr int kEscCommandMax = 8191;  ///< DroneCAN esc.RawCommand full scale

struct RotorParams {
  double thrust_coefficient_n_per_rad2_s2 = 1.2e-5;  ///< T = k_f w^2
  double drag_coefficient_nm_per_rad2_s2 = 1.92e-7;  ///< Q = k_m w^2
  double max_speed_rad_s = 816.5;                    ///< steady speed at command 8191
  double motor_time_constant_s = 0.025;              ///< first-order lag of w
  double inertia_kg_m2 = 2.5e-5;                     ///< rotor + motor bell, about its axis
};

struct VehicleParams {
  double mass_kg = 2.0;
  Eigen::Vector3d inertia_diag_kg_m2{0.0220, 0.0240, 0.0420};  ///< body x y z
  double arm_length_m = 0.25;
  RotorParams rotor{};
  Eigen::Vector3d linear_drag_n_per_m_s{0.25, 0.25,
                                        0.35};  ///< body x y z, on air-relative velocity
  double gravity_m_s2 = 9.80665;
};

/// Rotor k at azimuth 30 deg + 60 deg k (hex-X), body frame, z = 0.
Eigen::Vector3d rotor_position_m(const VehicleParams& vehicle, int rotor_index);
/// +1: drag reaction torque +k_m w^2 about body z (even k), -1: odd k.
int rotor_yaw_sign(int rotor_index);

/// Parameter perturbations of a run. effectiveness_delta scales the rotor torque the plant really
/// gets on each axis, paper order [pitch, roll, yaw]: tau_i -> (1 + delta_i) tau_i, |delta_i| < 1.
struct Perturbation {
  Eigen::Vector3d effectiveness_delta = Eigen::Vector3d::Zero();
  double inertia_scale = 1.0;
  double mass_scale = 1.0;
  double thrust_coefficient_scale = 1.0;
  double drag_coefficient_scale = 1.0;
};

}  // namespace hilbench::plant
