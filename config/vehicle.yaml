# Default vehicle: a 2 kg hex-X whose linearization at hover has the paper's nominal
# effectiveness aN = [2.9630, 1.8286, 0.3626] rad/s^2 per unit u (pitch, roll, yaw): the power
# distribution scale torque_per_unit_nm = aN_i * J_i (see docs/CONVENTIONS.md; checked by
# tests/server/linearization_test.cpp). Body-order vectors are [x, y, z].
vehicle:
  mass_kg: 2.0
  inertia_kg_m2: [0.0220, 0.0240, 0.0420]
  arm_length_m: 0.25
  gravity_m_s2: 9.80665
  linear_drag_n_per_m_s: [0.25, 0.25, 0.35]
  rotor:
    thrust_coefficient_n_per_rad2_s2: 1.2e-5   # T = k_f w^2, T_max = 8.0 N at 816.5 rad/s
    drag_coefficient_nm_per_rad2_s2: 1.92e-7   # Q = k_m w^2, k_m / k_f = 0.016 m
    max_speed_rad_s: 816.5                     # at ESC command 8191
    motor_time_constant_s: 0.025
    inertia_kg_m2: 2.5e-5
  torque_per_unit_nm:          # a_i2: body torque per unit of the controller's u_i
    pitch: 0.071112            # 2.9630 * 0.0240 (Jyy)
    roll: 0.0402292            # 1.8286 * 0.0220 (Jxx)
    yaw: 0.0152292             # 0.3626 * 0.0420 (Jzz)
