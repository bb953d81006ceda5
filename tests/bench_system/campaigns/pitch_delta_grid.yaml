# Six short hover runs over a grid of the pitch control-effectiveness perturbation, with loose
# checks: a campaign that spreads over several benches (campaign_benches_netns.sh), not a test of
# the controller. Each run is 3 s of steps after the runner's arming and settling.
campaign: pitch_delta_grid
description: six short hovers over delta_pitch in [-0.5, 0.5], loose checks
runs:
  - name: hover
    sweep:
      grid: {perturbation.effectiveness_delta.pitch: [-0.5, -0.3, -0.1, 0.1, 0.3, 0.5]}
    steps:
      - name: hover
        duration_s: 3
        reference: {pitch: 0, roll: 0, yaw: 0}
        checks:
          - {check: no_failsafe}
          - {check: max_abs_error_deg, axis: roll, limit: 5}
          - {check: max_abs_error_deg, axis: pitch, limit: 5}
