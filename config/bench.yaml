# Bench, sensors, disturbances, perturbations and references of a run. Defaults: the paper's
# simulation conditions (disturbances w_i of section 5) with no parameter perturbation.
bench:
  physics_rate_hz: 1000        # RK4 step rate
  duration_s: 20
  settle_time_s: 5             # metrics ignore the first settle_time_s
  seed: 1
  start: hover                 # hover | ground
  start_altitude_m: 10
  initial_euler_deg: [0, 0, 0] # pitch, roll, yaw
  log_rate_hz: 200
  actuation_delay_samples: 0

sensors:
  imu:                         # a 6-axis MEMS part (ICM-42688-class figures)
    rate_hz: 1000
    gyro:
      noise_density_rad_s_sqrt_hz: 8.7e-5      # 0.005 deg/s/sqrt(Hz)
      bias_rad_s: [2.0e-4, -1.5e-4, 1.0e-4]       # residual after the boot-time calibration
      bias_random_walk_rad_s_sqrt_s: 2.0e-5
      scale_error: [0.002, -0.001, 0.0015]
      full_scale_rad_s: 34.9                   # 2000 deg/s
      lsb_rad_s: 1.065e-3                      # 16 bit over +/-2000 deg/s
    accel:
      noise_density_m_s2_sqrt_hz: 1.2e-3       # 120 ug/sqrt(Hz)
      bias_m_s2: [0.005, -0.004, 0.006]        # residual after calibration
      bias_random_walk_m_s2_sqrt_s: 1.0e-4
      scale_error: [0.001, -0.001, 0.0005]
      full_scale_m_s2: 156.9                   # 16 g
      lsb_m_s2: 4.79e-3                        # 16 bit over +/-16 g
  mag:
    rate_hz: 100
    field_ned_gauss: [0.21, 0.0, 0.43]
    hard_iron_gauss: [0.0, 0.0, 0.0]           # residual after calibration
    noise_std_gauss: 0.002

disturbance:                   # angular accelerations [rad/s^2], paper section 5
  sine:
    pitch: {amplitude_rad_s2: 2, frequency_rad_s: 10, phase_rad: 0}              # 2 sin 10t
    roll: {amplitude_rad_s2: 10, frequency_rad_s: 10, phase_rad: 1.5707963267948966}  # 10 cos 10t
    yaw: {amplitude_rad_s2: 20, frequency_rad_s: 10, phase_rad: 0}               # 20 sin 10t
  step:
    pitch: {magnitude_rad_s2: 0, time_s: 0}
    roll: {magnitude_rad_s2: 0, time_s: 0}
    yaw: {magnitude_rad_s2: 0, time_s: 0}
  wind:
    mean_ned_m_s: [0, 0, 0]
    gust_std_m_s: 0
    gust_time_constant_s: 2

perturbation:
  effectiveness_delta: {pitch: 0, roll: 0, yaw: 0}   # a_i = aN_i (1 + delta_i)
  inertia_scale: 1
  mass_scale: 1
  thrust_coefficient_scale: 1
  drag_coefficient_scale: 1

reference:                     # r = offset + step + amplitude sin(frequency t + phase) [deg]
  pitch: {offset_deg: 0, amplitude_deg: 10, frequency_rad_s: 1, phase_rad: 0, step_deg: 0, step_time_s: 0}
  roll: {offset_deg: 0, amplitude_deg: 10, frequency_rad_s: 0.8, phase_rad: 0, step_deg: 0, step_time_s: 0}
  yaw: {offset_deg: 0, amplitude_deg: 20, frequency_rad_s: 0.5, phase_rad: 0, step_deg: 0, step_time_s: 0}
  altitude_m: 10

# The real-time bench (hilbench vehicle / the bench server); lockstep runs ignore these.
realtime:
  fifo_priority: 80            # SCHED_FIFO priority of the loop thread, 1..99; 0: no SCHED_FIFO
  lock_memory: true            # mlockall before the loop starts (no page faults in flight)
  cpu: -1                      # pin the loop thread to this CPU; -1: no pinning
  overrun_policy: catch_up     # skip | catch_up: what follows a tick that started late
  max_catch_up_ticks: 20       # catch_up: at most this many missed ticks back to back, then re-base
  lockstep: false              # true (serve --lockstep): bench time moves only by ADVANCE
  lockstep_fc_wait_s: 0.5      # lockstep: wait (wall clock) at most this for the FC's answer

telemetry:                     # publication rates, in bench time
  vehicle_state_rate_hz: 250   # true vehicle state; divides bench.physics_rate_hz
  imu_rate_hz: 250             # IMU samples; divides sensors.imu.rate_hz
  esc_rate_hz: 50              # ESC state; divides bench.physics_rate_hz
  statistics_rate_hz: 1        # bus and timing statistics
  status_rate_hz: 1            # bench status

dds:
  domain_id: 0                 # 0..232
  bench_id: bench0             # 1..31 characters of A-Z a-z 0-9 _ -
  profiles_file: dds/profiles.xml     # relative: to the config directory
  participant_profile: hilbench_loopback   # loopback only; profiles-network.xml for a network
  security:                    # DDS Security (docs/dds-security.md); files: scripts/make-dds-security
    enabled: false             # true: only authenticated, permitted participants reach the bench
    identity_ca: dds/security/ca.pem              # relative: to the config directory
    identity_certificate: dds/security/bench0.pem
    private_key: dds/security/bench0.key
    permissions_ca: dds/security/ca.pem
    governance: dds/security/governance.p7s
    permissions: dds/security/permissions_bench0.p7s

recording:
  enabled: true                # each real-time run in its own folder
  dir: runs                    # where the run folders go
  flush_interval_s: 0.5        # (0, 1]: flush recorded files at least this often
