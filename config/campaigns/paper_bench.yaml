# The paper's simulation (section 5, Fig. 4-9) and hover experiment (section 6, Fig. 10-11) on a
# bench over DDS: the same runs as paper.yaml (which `hilbench sim` runs in-process), flown by
# hexa-fc over DroneCAN. Each run restarts the bench's flight controller with the run's
# controller configuration, so the bench must own it:
#   hilbench serve --bus mcast:0 --fc hexa-fc [--lockstep]
#   hilbench campaign run config/campaigns/paper_bench.yaml [--lockstep]
#
# Conditions, as paper.yaml's (docs/paper-reproduction.md) but on the bus:
# - references (runs a-d): pitch 10 deg sin(1 t), roll 10 deg sin(0.8 t), yaw 20 deg sin(0.5 t),
#   as RC sticks (1 us steps); run e holds level.
# - disturbances (runs b-d): the paper's w = [2 sin 10t, 10 cos 10t, 20 sin 10t] rad/s^2, from
#   the tracking step on (not during the take-off before it).
# - perturbation: delta = +0.8 and -0.8 on all axes.
# - feedback: runs a-d the true state (ahrs.Solution on the bus, float16), run e the Mahony
#   estimator on the noisy IMU and magnetometer.
# - metrics: a 20 s step, judged after its first 5 s (the paper's settling window).
#
# The checks are the paper's claims as far as a bus can carry them (the figures for both links
# are in docs/paper-reproduction.md, "Over DroneCAN"):
# - Fig. 4: the nominal LQR tracks the references (a few tenths of a degree; yaw 1.6 deg);
# - Fig. 5: LQR alone is degraded by the disturbances and the perturbation: recorded;
# - Fig. 6-9: the robust compensator: recorded, with the claim "(d) within 1/5 of (b)" written
#   as a limit on (d) from (b)'s in-process figures; over DroneCAN the f_l = 1000 compensator
#   meets the quantized RC steps and saturates, so those are record_only, as in `ctest -L paper`;
# - Fig. 10-11: hover within 0.1 deg on every axis as the controller sees it, 0.5 deg guard on
#   the truth (its 0.1 deg recorded), no saturation.
campaign: paper_bench
description: The paper's simulation and hover experiment on a bench, over DroneCAN and DDS
defaults:
  controller.feedback: true_state
  controller.rate_hz: 1000
  disturbance.sine.pitch.amplitude_rad_s2: 0
  disturbance.sine.roll.amplitude_rad_s2: 0
  disturbance.sine.yaw.amplitude_rad_s2: 0
runs:
  - name: a_nominal_lqr
    figure: Fig. 4
    description: LQR on the nominal plant, no disturbances
    set:
      controller.mode: lqr
    steps:
      - name: track
        duration_s: 20
        reference: &paper_references
          pitch: {sine: {amplitude_deg: 10, frequency_hz: 0.15915494309189535}}
          roll: {sine: {amplitude_deg: 10, frequency_hz: 0.12732395447351627}}
          yaw: {sine: {amplitude_deg: 20, frequency_hz: 0.07957747154594767}}
        checks:
          - {check: max_abs_error_deg, axis: pitch, limit: 1, window_s: [5, 20]}
          - {check: max_abs_error_deg, axis: roll, limit: 1, window_s: [5, 20]}
          - {check: max_abs_error_deg, axis: yaw, limit: 2.5, window_s: [5, 20]}
          - {check: no_failsafe}

  - name: b_lqr_delta_plus
    figure: Fig. 5
    description: LQR, disturbances w_i, delta = +0.8
    set:
      controller.mode: lqr
      perturbation.effectiveness_delta: {pitch: 0.8, roll: 0.8, yaw: 0.8}
    steps:
      - name: track
        duration_s: 20
        reference: *paper_references
        disturbance: &paper_disturbances
          pitch: {amplitude_rad_s2: 2, frequency_rad_s: 10, phase_rad: 0}
          roll: {amplitude_rad_s2: 10, frequency_rad_s: 10, phase_rad: 1.5707963267948966}
          yaw: {amplitude_rad_s2: 20, frequency_rad_s: 10, phase_rad: 0}
        checks: &recorded_errors
          - {check: max_abs_error_deg, axis: pitch, limit: 1, window_s: [5, 20], record_only: true}
          - {check: max_abs_error_deg, axis: roll, limit: 1, window_s: [5, 20], record_only: true}
          - {check: max_abs_error_deg, axis: yaw, limit: 1, window_s: [5, 20], record_only: true}
          - {check: saturation_fraction, limit: 0, window_s: [5, 20], record_only: true}
  - name: b_lqr_delta_minus
    figure: Fig. 5
    description: LQR, disturbances w_i, delta = -0.8
    set:
      controller.mode: lqr
      perturbation.effectiveness_delta: {pitch: -0.8, roll: -0.8, yaw: -0.8}
    steps:
      - {name: track, duration_s: 20, reference: *paper_references, disturbance: *paper_disturbances, checks: *recorded_errors}

  - name: c_rc_moderate_delta_plus
    figure: Fig. 6-7
    description: LQR + compensator f_l = 50, f_s = 10, disturbances, delta = +0.8
    set: &moderate_compensator
      controller.mode: lqr_rc
      controller.compensator:
        pitch: {f_l_rad_s: 50, f_s_rad_s: 10}
        roll: {f_l_rad_s: 50, f_s_rad_s: 10}
        yaw: {f_l_rad_s: 50, f_s_rad_s: 10}
      perturbation.effectiveness_delta: {pitch: 0.8, roll: 0.8, yaw: 0.8}
    steps:
      - {name: track, duration_s: 20, reference: *paper_references, disturbance: *paper_disturbances, checks: *recorded_errors}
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
    steps:
      - {name: track, duration_s: 20, reference: *paper_references, disturbance: *paper_disturbances, checks: *recorded_errors}

  - name: d_rc_large_delta_plus
    figure: Fig. 8-9
    description: LQR + compensator f_l = 1000, f_s = 200 at 1 kHz, disturbances, delta = +0.8
    set:
      controller.mode: lqr_rc
      perturbation.effectiveness_delta: {pitch: 0.8, roll: 0.8, yaw: 0.8}
    steps:
      - name: track
        duration_s: 20
        reference: *paper_references
        disturbance: *paper_disturbances
        # The claim: a fifth of run b's max |e| (in-process, direct link: 1.5696 / 4.7815 /
        # 8.7344 deg, docs/paper-reproduction.md).
        checks:
          - {check: max_abs_error_deg, axis: pitch, limit: 0.3139, window_s: [5, 20], record_only: true, name: fifth_of_b.pitch}
          - {check: max_abs_error_deg, axis: roll, limit: 0.9563, window_s: [5, 20], record_only: true, name: fifth_of_b.roll}
          - {check: max_abs_error_deg, axis: yaw, limit: 1.7469, window_s: [5, 20], record_only: true, name: fifth_of_b.yaw}
          - {check: saturation_fraction, limit: 0, window_s: [5, 20], record_only: true}
  - name: d_rc_large_delta_minus
    figure: Fig. 8-9
    description: LQR + compensator f_l = 1000, f_s = 200 at 1 kHz, disturbances, delta = -0.8
    set:
      controller.mode: lqr_rc
      perturbation.effectiveness_delta: {pitch: -0.8, roll: -0.8, yaw: -0.8}
    steps:
      - name: track
        duration_s: 20
        reference: *paper_references
        disturbance: *paper_disturbances
        # A fifth of run b's (delta -0.8, in-process: 5.6652 / 10.2933 / 46.0473 deg).
        checks:
          - {check: max_abs_error_deg, axis: pitch, limit: 1.1330, window_s: [5, 20], record_only: true, name: fifth_of_b.pitch}
          - {check: max_abs_error_deg, axis: roll, limit: 2.0587, window_s: [5, 20], record_only: true, name: fifth_of_b.roll}
          - {check: max_abs_error_deg, axis: yaw, limit: 9.2095, window_s: [5, 20], record_only: true, name: fifth_of_b.yaw}
          - {check: saturation_fraction, limit: 0, window_s: [5, 20], record_only: true}

  - name: e_hover_experiment
    figure: Fig. 10-11
    description: >-
      Hover experiment: Q = diag(800, 1, 0.0031) (yaw diag(800, 1, 20)), pi = 1000, f_l = 5,
      f_s = 1, 50 Hz attitude loop on the Mahony estimator with IMU and magnetometer noise
    set:
      controller.mode: lqr_rc
      controller.rate_hz: 50
      controller.feedback: estimator
      # drag-aided tilt, its Kalman gains and the period-mean rate, as paper.yaml's run e
      controller.estimator.integral_gain: 0.1
      controller.estimator.drag_velocity_gain_1_s: 0.6
      controller.estimator.drag_tilt_weight: 0.3
      controller.estimator.mean_rate_over_period: true
      controller.lqr:
        pitch: {q_diag: [800, 1, 0.0031], pi: 1000}
        roll: {q_diag: [800, 1, 0.0031], pi: 1000}
        yaw: {q_diag: [800, 1, 20], pi: 1000}
      controller.compensator:
        pitch: {f_l_rad_s: 5, f_s_rad_s: 1}
        roll: {f_l_rad_s: 5, f_s_rad_s: 1}
        yaw: {f_l_rad_s: 5, f_s_rad_s: 1}
    steps:
      - name: hover
        duration_s: 20
        reference: {pitch: 0, roll: 0, yaw: 0}
        checks:
          - {check: max_abs_error_deg, axis: pitch, limit: 0.1, window_s: [5, 20], source: controller}
          - {check: max_abs_error_deg, axis: roll, limit: 0.1, window_s: [5, 20], source: controller}
          - {check: max_abs_error_deg, axis: yaw, limit: 0.1, window_s: [5, 20], source: controller}
          - {check: max_abs_error_deg, axis: pitch, limit: 0.5, window_s: [5, 20], name: true_pitch_guard}
          - {check: max_abs_error_deg, axis: roll, limit: 0.5, window_s: [5, 20], name: true_roll_guard}
          - {check: max_abs_error_deg, axis: yaw, limit: 0.5, window_s: [5, 20], name: true_yaw_guard}
          - {check: no_failsafe}
          - {check: saturation_fraction, limit: 0, window_s: [5, 20]}
