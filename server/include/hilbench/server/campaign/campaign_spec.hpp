#pragma once
// A scripted HIL campaign, as read from its YAML file (the schema: config/campaigns/schema.md;
// the shipped campaigns: config/campaigns/*.yaml). A campaign is metadata, configuration
// overlays and runs; a run is an ordered list of steps, optionally swept; a step has a duration,
// references, disturbances, perturbations, faults and checks. Everything a file can ask for is a
// bench action (a DDS command to the bench) or a check on its telemetry: a campaign runs no
// shell commands and names no files.
//
//   campaign: hover_faults                  # [a-z0-9_-], 1-64 characters
//   description: ...
//   defaults: {bench.duration_s: 20}        # config overlay for every run (dotted keys)
//   runs:
//     - name: rotor_loss                    # unique; names the run folder
//       set: {controller.mode: lqr_rc}      # this run's config overlay
//       seed: 7                             # optional; default: derived from the names
//       sweep:                              # optional: one run per combination
//         grid: {perturbation.effectiveness_delta.pitch: [-0.8, 0, 0.8]}
//         # or monte_carlo: {samples: 20, seed: 1,
//         #                  parameters: {perturbation.mass_delta: {uniform: [-0.2, 0.2]}}}
//       steps:
//         - name: hover
//           duration_s: 5
//           reference: {pitch: {step: {amplitude_deg: 5, at_s: 1}}, altitude_m: 2}
//           disturbance: {pitch: {amplitude_rad_s2: 2, frequency_rad_s: 10}}
//           perturbation: {effectiveness_delta.pitch: 0.8}
//           faults: [{fault: motor_loss, at_s: 1, motor: 2, thrust_fraction: 0}]
//           checks: [{check: max_abs_error_deg, axis: pitch, limit: 0.1, window_s: [1, 5]}]
//
// Precedence of configuration, lowest first: config files, campaign defaults, the run's set,
// the sweep's values, --set flags.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hilbench/server/config_tree.hpp"
#include "hilbench/server/fault_catalog.hpp"
#include "hilbench/server/reference_shape.hpp"

namespace hilbench::server::campaign {

/// Where something was written: "file:line".
struct SourcePlace {
  std::string file;
  int line = 0;
  std::string describe() const { return file + ":" + std::to_string(line); }
};

struct SineDisturbanceSpec {
  double amplitude_rad_s2 = 0.0;
  double frequency_rad_s = 0.0;
  double phase_rad = 0.0;
};

struct FaultSpec {
  FaultKind kind = FaultKind::kMotorLoss;
  double at_s = 0.0;                 ///< from the step's start
  std::optional<double> duration_s;  ///< cleared after this long; none: until the run ends
  std::array<double, 6> values{};    ///< in catalogue order, defaults filled in
  std::string target;                ///< CAN faults
  SourcePlace place;
};

enum class CheckKind : std::uint8_t {
  kMaxAbsErrorDeg,        ///< max |reference - angle| on an axis over the window <= limit
  kRmsErrorDeg,           ///< RMS of the error <= limit
  kOvershootPercent,      ///< step references: peak beyond the step / step size * 100 <= limit
  kSettlingTimeS,         ///< time after the step until |e| stays within band_deg <= limit
  kSteadyStateErrorDeg,   ///< mean |e| over the last last_s of the window <= limit
  kSaturationFraction,    ///< fraction of ESC samples with any rotor at 0 or full command <= limit
  kClosedLoopLatencyMs,   ///< the bench's closed-loop latency p99 over the window <= limit
  kMaxAbsAltitudeErrorM,  ///< max |altitude reference - altitude| <= limit
  kNoFailsafe,            ///< the flight controller reports no failsafe in the window
  kFailsafeWithinS,       ///< a failsafe within limit s of the step's first fault taking effect
  kEscTimeoutWithinS,     ///< ESC motor times out within limit s of the step's first fault
  kMaxTiltDeg,            ///< max(|pitch|, |roll|) <= limit (e.g. "stayed controlled")
};

struct CheckSpec {
  CheckKind kind = CheckKind::kMaxAbsErrorDeg;
  std::string name;  ///< e.g. "max_abs_error_deg.pitch"; unique within its step
  int axis = -1;     ///< 0 pitch, 1 roll, 2 yaw; -1 where none
  int motor = 0;     ///< kEscTimeoutWithinS: 1..6
  double limit = 0.0;
  double window_from_s = 0.0;  ///< from the step's start
  double window_to_s = 0.0;    ///< <= the step's duration
  double band_deg = 0.0;       ///< kSettlingTimeS
  double last_s = 1.0;         ///< kSteadyStateErrorDeg
  bool record_only = false;    ///< judged and recorded, but a miss does not fail the run
  /// Whose attitude the angle checks judge: the truth (vehicle_state) or the flight
  /// controller's own estimate (controller_state with error_from_controller), as the paper's
  /// hover experiment measured it.
  enum class Source : std::uint8_t { kTruth, kController } source = Source::kTruth;
  SourcePlace place;
};

struct StepSpec {
  std::string name;
  double duration_s = 0.0;
  StepReference reference{};  ///< axes default to hold 0; altitude < 0: unchanged
  bool has_reference = false;
  std::map<int, SineDisturbanceSpec> disturbance;  ///< by axis
  std::map<std::string, double> perturbation;      ///< key under perturbation. -> value
  std::vector<FaultSpec> faults;
  std::vector<CheckSpec> checks;
  SourcePlace place;
};

struct SweepParameter {
  std::string key;               ///< a dotted config key
  std::vector<double> values;    ///< grid
  double low = 0.0, high = 0.0;  ///< Monte Carlo: uniform on [low, high]
};

struct SweepSpec {
  enum class Kind { kNone, kGrid, kMonteCarlo } kind = Kind::kNone;
  std::vector<SweepParameter> parameters;  ///< in file order
  int samples = 0;                         ///< Monte Carlo
  std::uint64_t seed = 0;                  ///< Monte Carlo
};

struct RunSpec {
  std::string name;
  std::string description;
  std::string figure;
  YAML::Node set;  ///< config overlay, a map
  std::optional<std::uint64_t> seed;
  SweepSpec sweep;
  std::vector<StepSpec> steps;
  SourcePlace place;
  double duration_s() const;
};

struct CampaignSpec {
  std::string file;
  std::string name;
  std::string description;
  YAML::Node defaults;
  std::vector<RunSpec> runs;
};

/// Reads and validates a campaign file completely: structure, names, every step, fault and
/// check against its rules, every run's (and every sweep combination's) configuration against
/// the schema of `hilbench config --keys`. Throws ConfigError "file:line: key: what is wrong".
CampaignSpec load_campaign_spec(const std::string& path, const ConfigTree& base,
                                const std::vector<std::string>& cli_assignments = {});

const char* check_kind_name(CheckKind kind);

}  // namespace hilbench::server::campaign
