# One hover, judged on no failsafe and a tight attitude bound (campaign_stall_mcast.sh): the test
# holds the bench up (SIGSTOP) in its first attempt, so that attempt must be run again.
campaign: stall
description: a hover the bench is held up in
runs:
  - name: hover
    steps:
      - name: hover
        duration_s: 4
        reference: {pitch: 0, roll: 0, yaw: 0}
        checks:
          - {check: no_failsafe}
          - {check: max_abs_error_deg, axis: pitch, limit: 2}
          - {check: max_abs_error_deg, axis: roll, limit: 2}
