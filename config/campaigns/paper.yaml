# The paper's simulation (section 5, Fig. 4-9) and hover experiment (section 6, Fig. 10-11),
# reproduced on the nonlinear hexarotor plant in lockstep, in-process (`hilbench sim`). The same
# runs on a bench over DDS, flown by the hexa-fc process: paper_bench.yaml.
#
# Conditions (documented choices where the paper is silent):
# - plant: config/vehicle.yaml, nonlinear 6-DOF, 25 ms motor lag, ESC quantization, rotor
#   saturation; 1 kHz RK4 physics.
# - references (runs a-d): pitch 10 deg sin(1 t), roll 10 deg sin(0.8 t), yaw 20 deg sin(0.5 t)
#   (config/bench.yaml); the paper does not give its references. Run e holds level hover.
# - disturbances (runs b-d): the paper's w = [2 sin 10t, 10 cos 10t, 20 sin 10t] rad/s^2.
# - perturbation: "up to 80 %" is run at both ends, delta = +0.8 and delta = -0.8 on all axes.
# - feedback: runs a-d use the true state, like the paper's simulation; run e flies on the
#   Mahony estimator fed by the noisy IMU and magnetometer, like the experiment.
# - link: runs a-d (perfect state and reference knowledge, paper reproduction only) call the
#   controller directly; run e, the experiment, flies the bench's way: every sample, stick and
#   ESC command as DroneCAN frames on the in-process bus. Over DroneCAN the quantized sticks
#   (1 us = 0.09 deg) and float16 state excite the f_l = 1000 compensator of runs d into
#   saturation; the figures for every run over both links are in docs/paper-reproduction.md.
# - metrics: after a 5 s settling window, over 20 s runs.
campaign: paper
description: Robust optimal attitude control of multirotors, simulation and hover experiment
defaults:
  bench.duration_s: 20
  bench.settle_time_s: 5
  controller.feedback: true_state
  controller.rate_hz: 1000
  can.link: direct
runs:
  - name: a_nominal_lqr
    figure: Fig. 4
    description: LQR on the nominal plant, no disturbances
    set:
      controller.mode: lqr
      disturbance.sine.pitch.amplitude_rad_s2: 0
      disturbance.sine.roll.amplitude_rad_s2: 0
      disturbance.sine.yaw.amplitude_rad_s2: 0

  - name: b_lqr_delta_plus
    figure: Fig. 5
    description: LQR, disturbances w_i, delta = +0.8
    set:
      controller.mode: lqr
      perturbation.effectiveness_delta: {pitch: 0.8, roll: 0.8, yaw: 0.8}
  - name: b_lqr_delta_minus
    figure: Fig. 5
    description: LQR, disturbances w_i, delta = -0.8
    set:
      controller.mode: lqr
      perturbation.effectiveness_delta: {pitch: -0.8, roll: -0.8, yaw: -0.8}

  - name: c_rc_moderate_delta_plus
    figure: Fig. 6-7
    description: LQR + compensator f_l = 50, f_s = 10, disturbances, delta = +0.8
    set:
      controller.mode: lqr_rc
      controller.compensator:
        pitch: {f_l_rad_s: 50, f_s_rad_s: 10}
        roll: {f_l_rad_s: 50, f_s_rad_s: 10}
        yaw: {f_l_rad_s: 50, f_s_rad_s: 10}
      perturbation.effectiveness_delta: {pitch: 0.8, roll: 0.8, yaw: 0.8}
  - name: c_rc_moderate_delta_minus
    figure: Fig. 6-7
    description: LQR + compensator f_l = 50, f_s = 10, disturbances, delta = -0.8
    set:
      controller.mode: lqr_rc
      controller.compensator:
        pitch: {f_l_rad_s: 50, f_s_rad_s: 10}
        roll: {f_l_rad_s: 50, f_s_rad_s: 10}
        yaw: {f_l_rad_s: 50, f_s_rad_s: 10}
      perturbation.effectiveness_delta: {pitch: -0.8, roll: -0.8, yaw: -0.8}

  - name: d_rc_large_delta_plus
    figure: Fig. 8-9
    description: LQR + compensator f_l = 1000, f_s = 200 at 1 kHz, disturbances, delta = +0.8
    set:
      controller.mode: lqr_rc
      perturbation.effectiveness_delta: {pitch: 0.8, roll: 0.8, yaw: 0.8}
  - name: d_rc_large_delta_minus
    figure: Fig. 8-9
    description: LQR + compensator f_l = 1000, f_s = 200 at 1 kHz, disturbances, delta = -0.8
    set:
      controller.mode: lqr_rc
      perturbation.effectiveness_delta: {pitch: -0.8, roll: -0.8, yaw: -0.8}

  - name: e_hover_experiment
    figure: Fig. 10-11
    description: >-
      Hover experiment: Q = diag(800, 1, 0.0031) (yaw diag(800, 1, 20)), pi = 1000, f_l = 5,
      f_s = 1, 50 Hz attitude loop on the Mahony estimator with IMU and magnetometer noise
    set:
      controller.mode: lqr_rc
      controller.rate_hz: 50
      controller.feedback: estimator
      # drag-aided tilt, its Kalman gains and the period-mean rate (mahony_estimator.hpp; without
      # them 14-29 % of the 20 s windows of a 300 s hover exceed 0.1 deg controller-seen)
      controller.estimator.integral_gain: 0.1
      controller.estimator.drag_velocity_gain_1_s: 0.6
      controller.estimator.drag_tilt_weight: 0.3
      controller.estimator.mean_rate_over_period: true
      can.link: dronecan
      controller.lqr:
        pitch: {q_diag: [800, 1, 0.0031], pi: 1000}
        roll: {q_diag: [800, 1, 0.0031], pi: 1000}
        yaw: {q_diag: [800, 1, 20], pi: 1000}
      controller.compensator:
        pitch: {f_l_rad_s: 5, f_s_rad_s: 1}
        roll: {f_l_rad_s: 5, f_s_rad_s: 1}
        yaw: {f_l_rad_s: 5, f_s_rad_s: 1}
      disturbance.sine.pitch.amplitude_rad_s2: 0
      disturbance.sine.roll.amplitude_rad_s2: 0
      disturbance.sine.yaw.amplitude_rad_s2: 0
      reference.pitch.amplitude_deg: 0
      reference.roll.amplitude_deg: 0
      reference.yaw.amplitude_deg: 0
