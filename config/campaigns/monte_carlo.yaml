# Monte Carlo over the paper's +/-80 % control-effectiveness perturbation (delta_i uniform on
# [-0.8, 0.8] per axis, seeded: the same seed draws the same vehicles): each run hovers, then
# flies a 5 deg pitch step, on a real-time bench started with the hover experiment's controller
# (as config/campaigns/hover.yaml says). The step is judged as the flight controller sees it
# (its estimate): with IMU and magnetometer alone, a sustained tilt's acceleration drifts the
# estimate and the truth keeps tilting (README, "hilbench run"); the truth is guarded by a tilt
# bound. Runs spread over every bench heard (--bench ... for chosen ones).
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
      - name: hover
        duration_s: 3
        reference: {pitch: 0, roll: 0, yaw: 0}
        checks:
          - {check: no_failsafe}
          - {check: max_abs_error_deg, axis: pitch, limit: 0.5}
          - {check: max_abs_error_deg, axis: roll, limit: 0.5}
      - name: pitch_step
        duration_s: 4
        reference: {pitch: {step: {amplitude_deg: 5, at_s: 0.5}}, roll: 0, yaw: 0}
        checks:
          - {check: overshoot_percent, axis: pitch, limit: 30, source: controller}
          - {check: settling_time_s, axis: pitch, limit: 2.5, band_deg: 0.5, source: controller}
          - {check: max_abs_error_deg, axis: roll, limit: 1, source: controller}
          - {check: max_tilt_deg, limit: 20}
          - {check: overshoot_percent, axis: pitch, limit: 30, record_only: true, name: true_overshoot}
          - {check: no_failsafe}
