# The paper's hover experiment (section 6, campaign run e): 50 Hz attitude loop on the Mahony
# estimator, Q = diag(800, 1, 0.0031) (yaw diag(800, 1, 20)), pi = 1000, f_l = 5, f_s = 1, level
# references, no disturbance torques. Used by the real-bus hover tests (tests/can/system/).
controller:
  mode: lqr_rc
  rate_hz: 50
  feedback: estimator
  estimator:                   # drag-aided tilt, its Kalman gains, period-mean rate
    integral_gain: 0.1         #   (mahony_estimator.hpp, docs/paper-reproduction.md)
    drag_velocity_gain_1_s: 0.6
    drag_tilt_weight: 0.3
    mean_rate_over_period: true
  lqr:
    pitch: {q_diag: [800, 1, 0.0031], pi: 1000}
    roll: {q_diag: [800, 1, 0.0031], pi: 1000}
    yaw: {q_diag: [800, 1, 20], pi: 1000}
  compensator:
    pitch: {f_l_rad_s: 5, f_s_rad_s: 1}
    roll: {f_l_rad_s: 5, f_s_rad_s: 1}
    yaw: {f_l_rad_s: 5, f_s_rad_s: 1}
disturbance:
  sine:
    pitch: {amplitude_rad_s2: 0}
    roll: {amplitude_rad_s2: 0}
    yaw: {amplitude_rad_s2: 0}
reference:
  pitch: {amplitude_deg: 0}
  roll: {amplitude_deg: 0}
  yaw: {amplitude_deg: 0}
