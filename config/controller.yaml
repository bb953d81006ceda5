# The paper's robust optimal attitude controller, simulation set (section 5):
# Q_i = diag(100, 10, 1), pi_i = 1, f_l = 1000, f_s = 200, nominal aN from section 5.
# The hover-experiment set (section 6) is case e of config/campaigns/paper.yaml.
controller:
  mode: lqr_rc                 # lqr | lqr_rc
  rate_hz: 1000                # 50 .. 2000; must divide bench.physics_rate_hz
  discretization: tustin       # euler | zoh | tustin (see hilbench analyze)
  feedback: estimator          # estimator | true_state (paper reproduction only)
  nominal_effectiveness:
    pitch: 2.9630
    roll: 1.8286
    yaw: 0.3626
  lqr:
    pitch: {q_diag: [100, 10, 1], pi: 1}
    roll: {q_diag: [100, 10, 1], pi: 1}
    yaw: {q_diag: [100, 10, 1], pi: 1}
  compensator:
    pitch: {f_l_rad_s: 1000, f_s_rad_s: 200}
    roll: {f_l_rad_s: 1000, f_s_rad_s: 200}
    yaw: {f_l_rad_s: 1000, f_s_rad_s: 200}
  estimator:                   # Mahony filter with gyro-bias estimation
    proportional_gain: 1.0
    integral_gain: 0.05
    accel_weight: 1.0
    mag_weight: 0.1
    accel_gate_fraction: 0.15
    drag_velocity_gain_1_s: 0.0   # drag-aided tilt (mahony_estimator.hpp); 0: quasi-static
    drag_tilt_weight: 0.3         # its k_d (the quasi-static term's accel_weight)
    mean_rate_over_period: false  # controller's rate: mean over its period, not the last sample
  altitude_hold:               # thrust channel, so that hover is meaningful
    proportional_gain_1_s2: 4.0
    derivative_gain_1_s: 4.0
    integral_gain_1_s3: 1.0

# The flight controller's failsafe (hexa-fc and the lockstep's DroneCAN node; codes on the bus in
# docs/can-interface.md). Only while armed; it latches until the pilot re-arms (arm switch low,
# then high) with the trigger cleared.
failsafe:
  imu_timeout_s: 0.05          # no valid RawIMU for longer: IMU failsafe (>= 2 IMU periods)
  imu_reaction: motors_off     # level_and_descend | motors_off; without an IMU the loop is blind
  rc_timeout_s: 0.5            # no RCInput for longer (or the receiver's failsafe flag): RC failsafe
  rc_reaction: level_and_descend   # the IMU still works: level, hold yaw, descend
  descend_thrust_fraction: 0.9 # [0.5, 1): collective thrust while descending, times m g
