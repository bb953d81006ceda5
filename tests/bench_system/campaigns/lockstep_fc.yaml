# A lockstep bench that owns its flight controller (campaign_lockstep_fc_mcast.sh): runs that
# restart hexa-fc with their controller keys, and IMU silence timed in bench time.
campaign: lockstep_fc
description: serve --lockstep --fc hexa-fc, controller keys per run, bench-time failsafe
runs:
  # Figure 4's run, shortened: the nominal LQR on the true state (ahrs.Solution on the bus).
  - name: paper_a_short
    set:
      controller.mode: lqr
      controller.feedback: true_state
      controller.rate_hz: 1000
      disturbance.sine.pitch.amplitude_rad_s2: 0
      disturbance.sine.roll.amplitude_rad_s2: 0
      disturbance.sine.yaw.amplitude_rad_s2: 0
    steps:
      - name: track
        duration_s: 6
        reference:
          pitch: {sine: {amplitude_deg: 10, frequency_hz: 0.15915494309189535}}
          roll: {sine: {amplitude_deg: 10, frequency_hz: 0.12732395447351627}}
          yaw: {sine: {amplitude_deg: 20, frequency_hz: 0.07957747154594767}}
        checks:
          - {check: max_abs_error_deg, axis: pitch, limit: 1, window_s: [2, 6]}
          - {check: max_abs_error_deg, axis: roll, limit: 1, window_s: [2, 6]}
          - {check: max_abs_error_deg, axis: yaw, limit: 2.5, window_s: [2, 6]}
          - {check: no_failsafe}
  # f_l = 50 and f_s = 10: valid together, not f_l = 50 beside the startup f_s = 200 (staging).
  - name: moderate_compensator
    set:
      controller.compensator:
        pitch: {f_l_rad_s: 50, f_s_rad_s: 10}
        roll: {f_l_rad_s: 50, f_s_rad_s: 10}
        yaw: {f_l_rad_s: 50, f_s_rad_s: 10}
      disturbance.sine.pitch.amplitude_rad_s2: 0
      disturbance.sine.roll.amplitude_rad_s2: 0
      disturbance.sine.yaw.amplitude_rad_s2: 0
    steps:
      - name: hover
        duration_s: 3
        reference: {pitch: 0, roll: 0, yaw: 0}
        checks:
          - {check: max_abs_error_deg, axis: pitch, limit: 1}
          - {check: no_failsafe}
  # IMU silence: the failsafe 50 ms of bench time later (one IMU period and one telemetry
  # sample more allowed), however long the runner holds the bench between advances.
  - name: imu_silent
    set:
      disturbance.sine.pitch.amplitude_rad_s2: 0
      disturbance.sine.roll.amplitude_rad_s2: 0
      disturbance.sine.yaw.amplitude_rad_s2: 0
    steps:
      - {name: hover, duration_s: 2, reference: {pitch: 0, roll: 0, yaw: 0}}
      - name: imu_silent
        duration_s: 1
        faults: [{fault: imu_silent, at_s: 0.2}]
        checks:
          - {check: failsafe_within_s, limit: 0.06}
