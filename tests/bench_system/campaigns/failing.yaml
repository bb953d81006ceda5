# A campaign whose one check cannot pass (no hover is within 1e-6 deg): `hilbench campaign run`
# must exit 1 and report the failure in JUnit and the results store (campaign_mcast.sh).
campaign: must_fail
description: one impossible check
runs:
  - name: impossible
    steps:
      - name: hover
        duration_s: 1.5
        reference: {pitch: 0, roll: 0, yaw: 0}
        checks:
          - {check: max_abs_error_deg, axis: pitch, limit: 0.000001}
          - {check: no_failsafe}
