# Monte Carlo over the paper's +/-80 % control-effectiveness perturbation (delta_i uniform on
# [-0.8, 0.8] per axis, seeded: the same seed draws the same vehicles), each run a hover and a
# 5 deg pitch step on a real-time bench with the default configuration (the robust compensator
# on, f_l = 1000, f_s = 200). Runs spread over every bench heard (hilbench campaign run --bench
# ... for chosen ones).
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
      - name: pitch_step
        duration_s: 4
        reference: {pitch: {step: {amplitude_deg: 5, at_s: 0.5}}, roll: 0, yaw: 0}
        checks:
          - {check: overshoot_percent, axis: pitch, limit: 30}
          - {check: settling_time_s, axis: pitch, limit: 2.5, band_deg: 0.5}
          - {check: max_abs_error_deg, axis: roll, limit: 1}
          - {check: no_failsafe}
