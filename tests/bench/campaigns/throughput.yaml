# The throughput benchmark's campaign (scripts/bench-campaign-throughput): 10 s runs of level
# hover, each judged on the flight controller's own error and on no failsafe.
campaign: throughput
description: 10 s hover runs, for runs per minute
runs:
  - name: hover
    sweep:
      grid:
        perturbation.effectiveness_delta.pitch: [-0.6, -0.3, 0, 0.3, 0.6, 0.8]
    steps:
      - name: hover
        duration_s: 10
        reference: {pitch: 0, roll: 0, yaw: 0}
        checks:
          - {check: max_abs_error_deg, axis: pitch, limit: 1, source: controller}
          - {check: no_failsafe}
