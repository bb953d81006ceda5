# Monte Carlo over the paper's +/-80 % control-effectiveness perturbation (delta_i uniform on
# [-0.8, 0.8] per axis, seeded: the same seed draws the same vehicles): each run settles, hovers
# and flies a small pitch step, on a real-time (or lockstep) bench started with the hover
# experiment's controller (as config/campaigns/hover.yaml says). The hover is judged as the
# flight controller sees it (its estimate) and guarded on the truth; the step is recorded, not
# judged: with the hover gains the controller's own error after a 2 deg step decays over
# seconds, and with IMU and magnetometer alone a sustained tilt drifts the estimate while the
# truth keeps tilting (README, "Campaigns over DDS, measured").
campaign: monte_carlo
description: Hover and a pitch step over delta_i uniform on [-0.8, 0.8], seeded
runs:
  - name: delta_sweep
    sweep:
      monte_carlo:
        samples: 8
        seed: 2024
        parameters:
          perturbation.effectiveness_delta.pitch: {uniform: [-0.8, 0.8]}
          perturbation.effectiveness_delta.roll: {uniform: [-0.8, 0.8]}
          perturbation.effectiveness_delta.yaw: {uniform: [-0.8, 0.8]}
    steps:
      - name: settle
        duration_s: 6
        reference: {pitch: 0, roll: 0, yaw: 0}
      - name: hover
        duration_s: 6
        reference: {pitch: 0, roll: 0, yaw: 0}
        checks:
          - {check: no_failsafe}
          - {check: max_abs_error_deg, axis: pitch, limit: 0.3, source: controller}
          - {check: max_abs_error_deg, axis: roll, limit: 0.3, source: controller}
          - {check: max_abs_error_deg, axis: yaw, limit: 0.3, source: controller}
          - {check: max_tilt_deg, limit: 2}
      - name: pitch_step
        duration_s: 3
        reference: {pitch: {step: {amplitude_deg: 2, at_s: 0.5}}, roll: 0, yaw: 0}
        checks:
          - {check: no_failsafe}
          - {check: overshoot_percent, axis: pitch, limit: 30, source: controller, record_only: true}
          - {check: overshoot_percent, axis: pitch, limit: 30, record_only: true, name: true_overshoot}
