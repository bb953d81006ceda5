#pragma once
// Everything one lockstep run needs, typed and validated. The shipped config/*.yaml set every key
// (a test checks it) to the project's defaults, the paper's values: the simulation set of
// section 5 for the controller, the disturbances w_i, and a vehicle whose linearization at hover
// has the paper's nominal effectiveness aN. A key missing from a user's files keeps the code
// default of its struct: the same vehicle and controller, but ideal sensors, no disturbance and
// no reference motion.
#include <cstdint>
#include <string>
#include <vector>

#include "hilbench/can/bus_model/bit_timing.hpp"
#include "hilbench/controller/altitude_hold.hpp"
#include "hilbench/controller/attitude_controller.hpp"
#include "hilbench/controller/mahony_estimator.hpp"
#include "hilbench/fc_node/failsafe.hpp"
#include "hilbench/plant/disturbances.hpp"
#include "hilbench/plant/hexarotor_plant.hpp"
#include "hilbench/plant/imu_model.hpp"
#include "hilbench/server/config_tree.hpp"

namespace hilbench::server {

/// What the attitude controller is fed. kTrueState exists only to reproduce the paper's
/// simulations (which assume perfect state knowledge); every bench mode uses kEstimator.
enum class FeedbackMode { kEstimator, kTrueState };
enum class StartMode { kHover, kGround };

/// r(t) = offset + step (t >= step_time) + amplitude sin(frequency t + phase), per axis [deg].
struct AxisReference {
  double offset_deg = 0.0;
  double amplitude_deg = 0.0;
  double frequency_rad_s = 0.0;
  double phase_rad = 0.0;
  double step_deg = 0.0;
  double step_time_s = 0.0;
};

/// How `hilbench sim` connects the plant and the flight controller: through DroneCAN frames on
/// the in-process bus (the default, the same nodes and frames as a real-time bench), or by
/// direct function calls (kept to measure what the bus changes).
enum class LockstepLink { kDronecan, kDirect };
/// What an ESC node waits for before it spins its motor.
enum class EscArmingGate { kNone, kArmingStatus, kSafetyState };

/// The DroneCAN side of the bench (config/can.yaml): node IDs, rates, ESC behaviour, the RC
/// stick mapping, the battery. Defaults as in docs/can-interface.md.
struct CanBenchConfig {
  LockstepLink link = LockstepLink::kDronecan;
  bool fd = false;                ///< CAN FD frames (64-byte, no tail array optimization)
  bool latency_tag = true;        ///< hexa-fc tags each RawCommand with its IMU sample
  bool attitude_estimate = true;  ///< hexa-fc sends its attitude estimate after each step
  /// The bus's nominal bit rate: the load figures and the overload warning (vcan and the
  /// multicast bus have none; `hilbench can bridge` enforces one).
  double bitrate_bps = 1e6;
  /// CAN FD data phase (bit-rate switch when above bitrate_bps).
  double data_bitrate_bps = 4e6;
  can::bus_model::Stuffing load_stuffing = can::bus_model::Stuffing::kExact;
  int fc_node_id = 10;
  int esc_first_node_id = 21;  ///< ESC k (k = 0..5) has node ID esc_first_node_id + k
  int imu_node_id = 30;
  int mag_node_id = 31;
  int ahrs_node_id =
      32;  ///< true-state AHRS (ahrs.Solution), only in controller.feedback true_state
  int rc_node_id = 40;
  int battery_node_id = 50;
  double esc_status_rate_hz = 50.0;
  double esc_status_extended_rate_hz = 5.0;  ///< 0 = not sent
  double esc_command_timeout_s = 0.2;        ///< 0 = no timeout
  EscArmingGate esc_arming_gate = EscArmingGate::kNone;
  double rc_rate_hz = 50.0;
  double rc_max_tilt_deg = 30.0;    ///< pitch/roll stick at full deflection
  double rc_max_yaw_deg = 45.0;     ///< yaw stick at full deflection (an angle, not a rate)
  double rc_max_rate_deg_s = 45.0;  ///< rate feed-forward channels at full deflection
  double battery_rate_hz = 1.0;
  double battery_full_voltage_v = 16.8;  ///< 4S LiPo
  double battery_empty_voltage_v = 13.2;
  double battery_capacity_wh = 80.0;
  double battery_internal_resistance_ohm = 0.02;
  double esc_efficiency = 0.8;  ///< electrical power = mechanical rotor power / efficiency
};

/// What the real-time loop does after an overrun (a tick that started late): kSkip drops the
/// missed ticks and re-bases the schedule (simulated time loses them), kCatchUp runs them back to
/// back, at most max_catch_up_ticks, then re-bases.
enum class RealtimeOverrunPolicy { kSkip, kCatchUp };

/// How the real-time bench runs on its machine (config/bench.yaml, realtime:).
struct RealtimeConfig {
  int fifo_priority = 80;   ///< SCHED_FIFO priority 1..99; 0 = the default scheduler
  bool lock_memory = true;  ///< mlockall(MCL_CURRENT | MCL_FUTURE) before the loop starts
  int cpu = -1;             ///< the CPU the loop thread is pinned to; -1 = no pinning
  RealtimeOverrunPolicy overrun_policy = RealtimeOverrunPolicy::kCatchUp;
  int max_catch_up_ticks = 20;  ///< 1..1000
  /// serve --lockstep: bench time moves only by ADVANCE, as fast as the CPU and the flight
  /// controller allow (docs/realtime-bench.md, "Lockstep benches").
  bool lockstep = false;
  /// Lockstep: how long (wall clock) the bench waits for the flight controller's answer to the
  /// IMU sample its loop runs on before it steps on without it.
  double lockstep_fc_wait_s = 0.5;
};

/// Rates of the real-time bench's published telemetry (DDS), in bench time.
struct TelemetryConfig {
  double vehicle_state_rate_hz = 250.0;  ///< divides bench.physics_rate_hz
  double imu_rate_hz = 250.0;            ///< divides sensors.imu.rate_hz (every k-th sample)
  double esc_rate_hz = 50.0;             ///< divides bench.physics_rate_hz
  double statistics_rate_hz = 1.0;       ///< bus and timing statistics
  double status_rate_hz = 1.0;           ///< bench status
};

/// DDS Security of the bench's participant (docs/dds-security.md); relative paths: to the config
/// directory. The files are checked where the participant is made (dds_security_config.hpp).
struct DdsSecurityConfig {
  bool enabled = false;
  std::string identity_ca = "dds/security/ca.pem";
  std::string identity_certificate = "dds/security/bench0.pem";
  std::string private_key = "dds/security/bench0.key";
  std::string permissions_ca = "dds/security/ca.pem";
  std::string governance = "dds/security/governance.p7s";
  std::string permissions = "dds/security/permissions_bench0.p7s";
};

/// The bench's DDS participant.
struct DdsConfig {
  int domain_id = 0;                               ///< 0..232
  std::string bench_id = "bench0";                 ///< 1..31 of [A-Za-z0-9_-]; names the bench
  std::string profiles_file = "dds/profiles.xml";  ///< relative: to the config directory
  std::string participant_profile = "hilbench_loopback";
  DdsSecurityConfig security{};
};

/// Run recording of the real-time bench.
struct RecordingConfig {
  bool enabled = true;
  std::string dir = "runs";       ///< where run folders go (relative: to the working directory)
  double flush_interval_s = 0.5;  ///< (0, 1]
};

struct BenchConfig {
  plant::VehicleParams vehicle{};
  Eigen::Vector3d torque_per_unit_nm{0.071112, 0.0402292, 0.0152292};  ///< paper order

  controller::AttitudeControllerConfig attitude{};
  FeedbackMode feedback = FeedbackMode::kTrueState;
  controller::MahonyParams estimator{};
  controller::AltitudeHoldParams altitude_hold{};  ///< mass/thrust limits filled from vehicle

  double physics_rate_hz = 1000.0;
  double duration_s = 20.0;
  double settle_time_s = 5.0;
  std::uint64_t seed = 1;
  StartMode start = StartMode::kHover;
  double start_altitude_m = 10.0;
  Eigen::Vector3d initial_euler_deg = Eigen::Vector3d::Zero();  ///< paper order
  double log_rate_hz = 200.0;
  int actuation_delay_samples = 0;

  plant::ImuParams imu{};
  plant::MagParams mag{};
  plant::DisturbanceParams disturbance{};
  plant::Perturbation perturbation{};
  std::array<AxisReference, 3> reference{};
  double altitude_reference_m = 10.0;

  CanBenchConfig can{};
  /// The flight controller's failsafe (config/controller.yaml, failsafe:).
  fc_node::FailsafeConfig failsafe{};

  RealtimeConfig realtime{};
  TelemetryConfig telemetry{};
  DdsConfig dds{};
  RecordingConfig recording{};
};

/// Converts and validates a merged tree. Every key must be known (typos are errors), every
/// value of the right type and range; cross-field rules (rates dividing the physics rate,
/// settle time inside the run, motor lag resolvable by RK4) are checked too. Missing keys keep
/// the defaults above. Throws ConfigError naming source, key and problem.
BenchConfig build_bench_config(const ConfigTree& tree);

/// One line per schema key: "key  (type, range)  description" for `hilbench config --keys`.
std::vector<std::string> describe_config_keys();
/// Every schema key, in order.
std::vector<std::string> config_keys();
/// The effective value of a key in a built config, as YAML text (for `hilbench config --show`).
std::string config_value_text(const BenchConfig& config, const std::string& key);

/// A path from the configuration (dds.profiles_file, ...) as a process opens it: absolute as it
/// is, relative to config_dir otherwise.
std::string resolve_in_config_dir(const std::string& config_dir, const std::string& path);

/// Loads the standard files of a config directory (vehicle.yaml, controller.yaml, bench.yaml,
/// can.yaml).
ConfigTree load_config_dir(const std::string& config_dir);

/// The configuration a bench process runs with: the config directory, then each overlay file in
/// order (a YAML file of any sections, e.g. config/overlays/hover-experiment.yaml), then the
/// --set assignments. Throws ConfigError naming file, line and key.
ConfigTree load_config(const std::string& config_dir, const std::vector<std::string>& overlays,
                       const std::vector<std::string>& assignments);

}  // namespace hilbench::server
