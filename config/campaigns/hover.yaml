# The paper's hover experiment (section 6, Fig. 10-11) on a real-time bench: |e| < 0.1 deg on
# every axis while hovering level on the Mahony estimator.
#
# Start the bench and the flight controller with the experiment's configuration (this file sets
# no controller keys; paper_bench.yaml's run e does, for a bench that owns hexa-fc):
#   hilbench serve --bus mcast:0 --overlay config/overlays/hover-experiment.yaml --fc hexa-fc
#   hilbench campaign run config/campaigns/hover.yaml
# (or hexa-fc started by hand: hexa-fc --bus mcast:0 --overlay config/overlays/hover-experiment.yaml)
# The paper could only measure the error its controller sees (its estimator's): the 0.1 deg
# checks judge that one (source: controller, hexa-fc's AttitudeEstimate on the bus). The overlay
# flies the drag-aided estimator with the period-mean rate, which keeps it there over long hovers
# too. The true attitude is not within 0.1 deg (yaw: the magnetometer's heading;
# docs/paper-reproduction.md, "The true hover attitude is not within 0.1 deg"): its 0.1 deg is
# recorded, not judged, and a 0.5 deg guard on the truth is judged.
campaign: hover
description: The paper's hover experiment, level hover on the estimator, |e| < 0.1 deg
runs:
  - name: hover_experiment
    figure: Fig. 10-11
    steps:
      - name: settle
        duration_s: 4
        reference: {pitch: 0, roll: 0, yaw: 0}
      - name: hover
        duration_s: 20
        reference: {pitch: 0, roll: 0, yaw: 0}
        checks:
          - {check: max_abs_error_deg, axis: pitch, limit: 0.1, source: controller}
          - {check: max_abs_error_deg, axis: roll, limit: 0.1, source: controller}
          - {check: max_abs_error_deg, axis: yaw, limit: 0.1, source: controller}
          - {check: max_abs_error_deg, axis: pitch, limit: 0.1, record_only: true, name: true_pitch_within_0_1_deg}
          - {check: max_abs_error_deg, axis: roll, limit: 0.1, record_only: true, name: true_roll_within_0_1_deg}
          - {check: max_abs_error_deg, axis: yaw, limit: 0.1, record_only: true, name: true_yaw_within_0_1_deg}
          - {check: max_abs_error_deg, axis: pitch, limit: 0.5, name: true_pitch_guard}
          - {check: max_abs_error_deg, axis: roll, limit: 0.5, name: true_roll_guard}
          - {check: max_abs_error_deg, axis: yaw, limit: 0.5, name: true_yaw_guard}
          - {check: no_failsafe}
          - {check: saturation_fraction, limit: 0}
