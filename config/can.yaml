# The DroneCAN side of the bench: node IDs, rates, ESC behaviour, RC stick mapping, battery.
# Every message, rate and unit is listed in docs/can-interface.md.
can:
  link: dronecan               # hilbench sim: dronecan (in-process bus) | direct (for comparison)
  fd: false                    # CAN FD frames (64 bytes, no tail array optimization)
  bitrate_bps: 1000000         # the bus the load is measured against (classic CAN 1 Mbit/s)
  data_bitrate_bps: 4000000    # CAN FD data phase (bit-rate switch when above bitrate_bps)
  load_stuffing: exact         # none | worst_case | exact: stuff bits in the bus load
  latency_tag: true            # hexa-fc: hilbench.debug.LatencyTag after each RawCommand (docs/timing.md)
  attitude_estimate: true      # hexa-fc: hilbench.debug.AttitudeEstimate after each step (docs/can-interface.md)
  node_id:
    flight_controller: 10      # ArduPilot's default (CAN_D1_UC_NODE)
    esc_first: 21              # ESC k (k = 0..5) is node 21 + k
    imu: 30
    magnetometer: 31
    ahrs: 32                   # true-state ahrs.Solution, only with controller.feedback true_state
    rc_receiver: 40
    battery: 50
  esc:
    status_rate_hz: 50         # AP_Periph's ESC_TELEM_RATE default
    status_extended_rate_hz: 5 # AP_Periph's ESC_EXT_TLM_RATE default
    command_timeout_s: 0.2     # AP_Periph's ESC_CMD_TIMO default; 0 disables
    arming_gate: none          # none | arming_status | safety_state
    efficiency: 0.8            # rotor power / electrical power (current telemetry)
  rc:
    rate_hz: 50
    max_tilt_deg: 30           # pitch/roll reference at 2000 us (1000 us: -30, 1500 us: 0)
    max_yaw_deg: 45            # yaw reference (an angle) at 2000 us
    max_rate_deg_s: 45         # reference-rate feed-forward (channels 6-8) at 2000 us
  battery:
    rate_hz: 1
    full_voltage_v: 16.8       # 4S LiPo
    empty_voltage_v: 13.2
    capacity_wh: 80
    internal_resistance_ohm: 0.02
