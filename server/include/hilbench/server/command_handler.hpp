#pragma once
// Validation and routing of bench commands (hilbench/command on DDS, or any other front end):
// every command addressed to this bench gets exactly one answer that says what was done or why
// not. Commands for the real-time thread (reset, arm/disarm, references, RC profile, pause,
// resume, shutdown, model changes) go through its command queue and are answered when the tick
// that applied them reports back (CommandOutcome); recording commands are carried out by the
// pump; invalid or refused ones are answered at once. Runs on the command thread (one producer
// of the real-time command queue); it may allocate.
//
// Parameters (Command.idl):
//   SET_REFERENCE     values[0..2] pitch, roll, yaw [deg]: |pitch|,|roll| <= can.rc.max_tilt_deg,
//                     |yaw| <= can.rc.max_yaw_deg (what the sticks can say); values[3] altitude
//                     [m] in [0, 500]. The pilot then holds them.
//   SET_RC_PROFILE    text "config" (the configured reference signals) or "mission" (the
//                     default mission: take-off, hover, steps, land)
//   SET_DISTURBANCE   name "pitch" | "roll" | "yaw": a sine of values[0] rad/s^2, values[1] rad/s,
//                     phase values[2] rad on that axis (disturbance.sine.<axis>.*)
//   SET_PERTURBATION  name a key under perturbation. (e.g. "effectiveness_delta.yaw",
//                     "mass_scale"), values[0] its value, checked as the config file would be
//   START_RECORDING   text empty: the bench records into recording.dir (paths are the bench's)
//   INJECT_FAULT      name a fault of fault_catalog.hpp, values its parameters in catalogue order
//                     (check_fault_parameters), text a CAN fault's target (check_fault_target:
//                     "all", "id:0x...", a data type's full name); INVALID with the catalogue's
//                     message when one is wrong, REFUSED "not implemented yet" for the faults
//                     this bench cannot inject yet (fault_implemented())
//   CLEAR_FAULT       name a fault's name or "all"
//   SET_PARAMETER     name a key (bench_may_set(); flight_controller_key() too on a bench that
//                     owns its flight controller), text its value (or values[0]); no name and
//                     text "": back to the startup configuration (flight-controller keys
//                     dropped); text "begin": stage from the startup configuration (keys are
//                     then answered DONE "staged", checked as values only) until text "commit"
//                     checks them together and applies them as one model change
//   ADVANCE           values[0] seconds of bench time in (0, 3600] (INVALID otherwise); REFUSED on
//                     a real-time bench (realtime.lockstep false); the real-time thread refuses a
//                     second one while one runs and answers DONE when the target is reached
// A model change builds a new plant/disturbance model here and hands it to the real-time thread.
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "hilbench/server/bench_config.hpp"
#include "hilbench/server/bench_pump.hpp"
#include "hilbench/server/config_tree.hpp"
#include "hilbench/server/fault_catalog.hpp"
#include "hilbench/server/flight_controller_host.hpp"
#include "hilbench/server/realtime_bench.hpp"

namespace hilbench::server {

/// The command kinds, in Command.idl's order.
enum class CommandKindCode : int {
  kReset = 0,
  kArm,
  kDisarm,
  kSetReference,
  kSetRcProfile,
  kSetDisturbance,
  kSetPerturbation,
  kPause,
  kResume,
  kStartRecording,
  kStopRecording,
  kShutdown,
  kInjectFault,
  kClearFault,
  kSetParameter,
  kSetReferenceProgram,
  kAdvance,
};
/// The prefixes of the keys SET_PARAMETER may change: the bench's own model (the flight
/// controller's configuration is its process's, out of the bench's reach).
bool bench_may_set(const std::string& key);
const char* command_kind_name(int kind);
/// False for the catalogue's faults this bench does not inject yet (INJECT_FAULT refuses them).
bool fault_implemented(FaultKind kind);

struct CommandRequest {
  std::uint32_t id = 0;  ///< the bench's own sequence number (front ends map their IDs)
  int kind = 0;
  std::string name;
  std::array<double, 6> values{};
  std::string text;
  /// Who sent it (Command.sender; empty: a caller in this process). A staging (SET_PARAMETER
  /// "begin" .. "commit") belongs to its sender: until it commits, SET_PARAMETER from any other
  /// sender is REFUSED, so a CLI command cannot land in a runner's run.
  std::string sender;
};

/// Command.idl's CommandResult.
enum class CommandResultCode : int { kDone = 0, kRefused = 1, kInvalid = 2 };

struct CommandReply {
  bool pending = false;  ///< queued for the real-time thread: its CommandOutcome answers
  CommandResultCode result = CommandResultCode::kDone;
  std::string message;
};

struct RecordingSettings {
  bool enabled = true;
  std::string base_dir;
  std::string bench_id;
  std::string bus;
  std::vector<std::string> config_lines;
  nlohmann::json meta;
};

class CommandHandler {
 public:
  CommandHandler(ConfigTree tree, const BenchConfig& config, RealtimeBench& bench, BenchPump& pump,
                 RecordingSettings recording);
  CommandReply handle(const CommandRequest& request);
  /// The configuration the bench's model is built from now.
  const ConfigTree& tree() const { return tree_; }
  /// The flight-controller process this bench owns (nullptr: none, the default). With one,
  /// SET_PARAMETER also takes flight_controller_key()s (a program other than hexa-fc: REFUSED):
  /// they and the run's other keys hexa-fc reads (flight_controller_reads) are staged for it (the
  /// bench's own side, e.g. the true-state AHRS of controller.feedback, adopts them at once), and
  /// INJECT_FAULT fc_restart restarts the process with them when they differ from what it runs
  /// with (otherwise it is the RestartNode request as on any bench). RESET ends a staging left
  /// open. Not owned.
  void set_flight_controller_host(FlightControllerHost* host) { host_ = host; }
  /// The flight controller's assignments staged since the startup configuration.
  const std::vector<std::string>& staged_fc_assignments() const { return fc_assignments_; }

 private:
  CommandReply change_model(const CommandRequest& request, const std::string& assignment_a,
                            const std::vector<std::string>& more);
  /// Builds the model of `next` and hands it to the real-time thread; tree_ = next on success.
  CommandReply install_model(const CommandRequest& request, ConfigTree next);
  CommandReply to_realtime(const BenchCommand& command, const std::string& what);
  CommandReply inject_fault(const CommandRequest& request);
  CommandReply clear_fault(const CommandRequest& request);
  CommandReply set_parameter(const CommandRequest& request);
  CommandReply restart_owned_flight_controller();
  CommandReply set_reference_program(const CommandRequest& request);

  ConfigTree tree_;
  const ConfigTree initial_tree_;  ///< as the bench started: SET_PARAMETER with no name
  const BenchConfig& config_;
  RealtimeBench& bench_;
  BenchPump& pump_;
  RecordingSettings recording_;
  bool paused_ = false;
  FlightControllerHost* host_ = nullptr;
  std::vector<std::string> fc_assignments_;
  /// SET_PARAMETER "begin" .. "commit": keys applied together (one model change, one check of
  /// the rules between keys), from the startup configuration.
  struct Staging {
    ConfigTree tree;
    std::vector<std::string> fc_assignments;
    std::string sender;  ///< whose "begin" opened it
  };
  std::optional<Staging> staging_;
};

}  // namespace hilbench::server
