# Rates for a User-Mode Linux guest: one CPU whose system calls cost tens of microseconds, so the
# bus traffic is cut to about a tenth (RawIMU alone is 7 frames per sample, ESC Status 2): 500 Hz
# physics, 100 Hz IMU, 50 Hz magnetometer, 25 Hz ESC Status. Message types, node IDs and
# everything else stay as configured. With 250 Hz IMU and 50 Hz ESC Status (2500 frames/s) the
# guest ran at 0.69-0.78x real time with a vehicle tick overrun on 90 % of ticks, and hexa-fc's
# kernel receive queue dropped 1800-3700 frames per 12 s hover: a CI run lost RC input for 0.5 s
# that way and failed on the RC failsafe.
bench:
  physics_rate_hz: 500
  log_rate_hz: 50
sensors:
  imu:
    rate_hz: 100
  mag:
    rate_hz: 50
can:
  esc:
    status_rate_hz: 25
# DDS telemetry at a fifth of the default rates: over the guest's loopback UDP (no data sharing,
# server/dds/src/reader_core.cpp) the default 250 Hz starved the reliable status topics.
telemetry:
  vehicle_state_rate_hz: 50
  imu_rate_hz: 50              # a divisor of the IMU rate
  esc_rate_hz: 25
# The guest's timer stalls reach tens of milliseconds (51 ms measured); a 50 ms IMU-silence
# failsafe would stop the motors on a stall of the guest, not of the bench.
failsafe:
  imu_timeout_s: 0.25
# One CPU: a SCHED_FIFO vehicle would starve the flight controller in the same guest during
# its catch-up bursts (measured: hexa-fc's 50 ms IMU-silence failsafe flapping), so the guest
# runs the vehicle on the normal scheduler.
realtime:
  fifo_priority: 0
