# The paper's hover experiment (section 6, Fig. 10-11) on a real-time bench: |e| < 0.1 deg on
# every axis while hovering level on the Mahony estimator.
#
# Start the bench and the flight controller with the experiment's configuration (the flight
# controller's gains and 50 Hz loop are its own process's, out of the campaign's reach):
#   hilbench serve --bus mcast:0 --overlay config/overlays/hover-experiment.yaml
#   hexa-fc --bus mcast:0 --overlay config/overlays/hover-experiment.yaml
#   hilbench campaign run config/campaigns/hover.yaml
# The error is the truth's (vehicle_state) against the pilot's reference (rc_reference).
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
          - {check: max_abs_error_deg, axis: pitch, limit: 0.1}
          - {check: max_abs_error_deg, axis: roll, limit: 0.1}
          - {check: max_abs_error_deg, axis: yaw, limit: 0.1}
          - {check: rms_error_deg, axis: pitch, limit: 0.05}
          - {check: rms_error_deg, axis: roll, limit: 0.05}
          - {check: rms_error_deg, axis: yaw, limit: 0.05}
          - {check: no_failsafe}
          - {check: saturation_fraction, limit: 0}
