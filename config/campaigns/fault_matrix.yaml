# The fault matrix: one fault per run on a hovering hexarotor, and what must (or may) follow.
# Run it on a bench and hexa-fc started with the hover experiment's configuration (a hover with
# no disturbance torques; the default configuration flies the paper's 2 / 10 / 20 rad/s^2
# disturbance sines, beyond the hexarotor's yaw authority, so nothing there is a plain hover):
#   hilbench serve --bus mcast:0 --overlay config/overlays/hover-experiment.yaml --fc hexa-fc &
#   hilbench campaign run config/campaigns/fault_matrix.yaml [--lockstep, with serve --lockstep]
# Expected outcomes (the limits come from the default configuration's timeouts):
# - an ESC that goes silent ignores its commands: its command timeout (can.esc.command_timeout_s,
#   0.2 s) stops that motor; the check allows one ESC telemetry period (20 ms at 50 Hz) and
#   rounding more (0.23 s);
# - IMU silence latches the flight controller's IMU failsafe after failsafe.imu_timeout_s (50 ms);
#   the check allows one IMU period and one telemetry sample more (60 ms in all);
# - one lost rotor: a hexarotor may stay controlled or not; the outcome (its tilt) is recorded,
#   not judged.
campaign: fault_matrix
description: One fault per run on a hovering hexarotor, with the outcome each must have
runs:
  - name: esc_silent_motor3
    steps:
      - {name: hover, duration_s: 3, reference: {pitch: 0, roll: 0, yaw: 0}}
      - name: esc_silent
        duration_s: 1.5
        faults: [{fault: esc_silent, at_s: 0.2, motor: 3}]
        checks:
          - {check: esc_timeout_within_s, motor: 3, limit: 0.23}
  - name: imu_silent
    steps:
      - {name: hover, duration_s: 3, reference: {pitch: 0, roll: 0, yaw: 0}}
      - name: imu_silent
        duration_s: 1
        faults: [{fault: imu_silent, at_s: 0.2}]
        checks:
          - {check: failsafe_within_s, limit: 0.06}
  - name: rotor_loss_motor1
    steps:
      - name: hover
        duration_s: 3
        reference: {pitch: 0, roll: 0, yaw: 0}
        checks:
          - {check: no_failsafe}
      - name: rotor_lost
        duration_s: 4
        faults: [{fault: motor_loss, at_s: 0.2, motor: 1, thrust_fraction: 0}]
        checks:
          - {check: max_tilt_deg, limit: 10, record_only: true, name: stayed_within_10_deg}
          - {check: max_abs_altitude_error_m, limit: 1, record_only: true}
  - name: imu_gyro_bias
    steps:
      - {name: hover, duration_s: 3, reference: {pitch: 0, roll: 0, yaw: 0}}
      - name: biased
        duration_s: 4
        faults: [{fault: imu_bias, at_s: 0.2, gyro_x_rad_s: 0.02}]
        checks:
          - {check: no_failsafe}
          - {check: max_abs_error_deg, axis: roll, limit: 5, record_only: true}
  - name: rawimu_frames_dropped
    steps:
      - {name: hover, duration_s: 3, reference: {pitch: 0, roll: 0, yaw: 0}}
      - name: dropping
        duration_s: 3
        faults: [{fault: can_drop, at_s: 0.2, target: uavcan.equipment.ahrs.RawIMU, rate: 0.2}]
        checks:
          - {check: no_failsafe}
          - {check: max_abs_error_deg, axis: pitch, limit: 1}
          - {check: max_abs_error_deg, axis: roll, limit: 1}
