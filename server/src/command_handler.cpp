#include "hilbench/server/command_handler.hpp"

#include <cmath>
#include <sstream>

#include "hilbench/server/fault_state.hpp"
#include "vehicle_simulation.hpp"

namespace hilbench::server {
namespace {

constexpr const char* kKindNames[] = {"RESET",
                                      "ARM",
                                      "DISARM",
                                      "SET_REFERENCE",
                                      "SET_RC_PROFILE",
                                      "SET_DISTURBANCE",
                                      "SET_PERTURBATION",
                                      "PAUSE",
                                      "RESUME",
                                      "START_RECORDING",
                                      "STOP_RECORDING",
                                      "SHUTDOWN",
                                      "INJECT_FAULT",
                                      "CLEAR_FAULT",
                                      "SET_PARAMETER",
                                      "SET_REFERENCE_PROGRAM",
                                      "ADVANCE"};
constexpr int kKindCount = static_cast<int>(sizeof kKindNames / sizeof kKindNames[0]);

CommandReply answer(CommandResultCode result, std::string message) {
  CommandReply r;
  r.result = result;
  r.message = std::move(message);
  return r;
}

std::string fault_names() {
  std::string names;
  for (const FaultInfo& f : fault_catalog()) {
    if (!names.empty()) names += ", ";
    names += f.name;
  }
  return names;
}

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace

const char* command_kind_name(int kind) {
  return kind >= 0 && kind < kKindCount ? kKindNames[kind] : "UNKNOWN";
}

// Every kind is real now. A new kind starts here as false (INJECT_FAULT answers REFUSED "not
// implemented yet") until the bench can do it.
bool fault_implemented(FaultKind /*kind*/) { return true; }

bool flight_controller_key(const std::string& key) {
  return key.rfind("controller.", 0) == 0 || key.rfind("failsafe.", 0) == 0;
}

bool flight_controller_reads(const std::string& key) {
  return flight_controller_key(key) || key.rfind("vehicle.", 0) == 0 ||
         key.rfind("sensors.", 0) == 0;
}

CommandReply CommandHandler::restart_owned_flight_controller() {
  const std::string failure = host_->restart(fc_assignments_);
  if (!failure.empty()) {
    return answer(CommandResultCode::kRefused, "INJECT_FAULT fc_restart: " + failure);
  }
  std::string what;
  for (const std::string& a : fc_assignments_) what += (what.empty() ? "" : ", ") + a;
  return answer(CommandResultCode::kDone,
                "fc_restart: restarted " + host_->describe() + " with " +
                    (what.empty() ? std::string("the startup configuration") : what));
}

CommandReply CommandHandler::inject_fault(const CommandRequest& r) {
  const std::optional<FaultKind> kind = fault_kind_from_name(r.name);
  // A restart applies the staged flight-controller configuration, as a reboot applies firmware
  // parameters (and starts a process that has exited); with nothing new staged it is the
  // RestartNode request below.
  if (kind == FaultKind::kFcRestart && host_ != nullptr &&
      (fc_assignments_ != host_->running_assignments() || !host_->running())) {
    return restart_owned_flight_controller();
  }
  if (!kind) {
    return answer(CommandResultCode::kInvalid,
                  "INJECT_FAULT: no fault named '" + r.name + "'; the faults: " + fault_names());
  }
  const FaultInfo& info = fault_info(*kind);
  const std::string wrong = check_fault_parameters(*kind, r.values);
  if (!wrong.empty()) return answer(CommandResultCode::kInvalid, "INJECT_FAULT: " + wrong);
  BenchCommand c;
  c.id = r.id;
  c.kind = BenchCommandKind::kInjectFault;
  c.fault.kind = *kind;
  c.fault.values = r.values;
  if (info.takes_target) {
    const std::string bad = check_fault_target(r.text);
    if (!bad.empty()) {
      return answer(CommandResultCode::kInvalid,
                    "INJECT_FAULT: " + std::string(info.name) + ": " + bad);
    }
    c.fault.target = *parse_fault_target(r.text);
  }
  if (!fault_implemented(*kind)) {
    return answer(CommandResultCode::kRefused,
                  "INJECT_FAULT: " + std::string(info.name) + ": not implemented yet");
  }
  return to_realtime(c, "INJECT_FAULT");
}

bool bench_may_set(const std::string& key) {
  static const char* kPrefixes[] = {"vehicle.", "sensors.", "disturbance.", "perturbation.",
                                    "bench.seed"};
  for (const char* p : kPrefixes) {
    if (key.rfind(p, 0) == 0) return true;
  }
  return false;
}

CommandReply CommandHandler::set_parameter(const CommandRequest& r) {
  if (staging_ && r.sender != staging_->sender) {
    return answer(CommandResultCode::kRefused,
                  "SET_PARAMETER: the bench is staging a run's keys for sender '" +
                      staging_->sender +
                      "' (between its \"begin\" and \"commit\"); send again once it has "
                      "committed, or RESET the bench to end that staging");
  }
  if (r.name.empty()) {
    if (r.text.empty()) {
      // Back to the configuration the bench started with: a campaign run starts from it.
      CommandReply reply = install_model(r, initial_tree_);
      if (reply.pending) {
        fc_assignments_.clear();
        staging_.reset();
      }
      return reply;
    }
    if (r.text == "begin") {
      staging_ = Staging{initial_tree_, {}, r.sender};
      return answer(CommandResultCode::kDone,
                    "SET_PARAMETER: staging from the startup configuration; keys are checked "
                    "together and applied by \"commit\"");
    }
    if (r.text == "commit") {
      if (!staging_) {
        return answer(CommandResultCode::kRefused,
                      "SET_PARAMETER commit: nothing staged (send \"begin\" first)");
      }
      Staging staged = std::move(*staging_);
      staging_.reset();
      CommandReply reply = install_model(r, std::move(staged.tree));
      if (reply.pending) fc_assignments_ = std::move(staged.fc_assignments);
      return reply;
    }
    return answer(CommandResultCode::kInvalid,
                  "SET_PARAMETER with no name: text '" + r.text +
                      "' is none of \"\" (the startup configuration), \"begin\", \"commit\"");
  }
  const bool for_flight_controller = flight_controller_key(r.name);
  if (for_flight_controller && host_ == nullptr) {
    return answer(CommandResultCode::kRefused,
                  "SET_PARAMETER: '" + r.name +
                      "' configures the flight controller, which this bench does not own; start "
                      "the bench with `hilbench serve --fc PROGRAM` to let it restart its flight "
                      "controller with a run's configuration, or start the flight controller "
                      "with it");
  }
  if (for_flight_controller && !host_->takes_config()) {
    return answer(CommandResultCode::kRefused,
                  "SET_PARAMETER: '" + r.name + "' configures the flight controller, and " +
                      host_->describe() +
                      " is not hexa-fc: it brings its own parameters (a run with this key would "
                      "fly without it)");
  }
  if (r.name.find('=') != std::string::npos || (!bench_may_set(r.name) && !for_flight_controller)) {
    return answer(CommandResultCode::kInvalid,
                  "SET_PARAMETER: '" + r.name +
                      "' is not a key of the bench's model (vehicle.*, sensors.*, disturbance.*, "
                      "perturbation.*, bench.seed) nor of the flight controller's (controller.*, "
                      "failsafe.*)");
  }
  const std::string assignment =
      r.name + "=" + (r.text.empty() ? number_text(r.values[0]) : r.text);
  // What the owned hexa-fc is started with at the next fc_restart.
  const bool passes_to_fc =
      host_ != nullptr && host_->takes_config() && flight_controller_reads(r.name);
  if (staging_) {
    // Checked as a value here, against the other keys at "commit" (f_l > f_s, rates that divide).
    try {
      staging_->tree.apply_assignment(
          assignment, "command " + std::to_string(r.id) + " (SET_PARAMETER, staged)");
    } catch (const std::exception& e) {
      return answer(CommandResultCode::kInvalid, e.what());
    }
    if (passes_to_fc) staging_->fc_assignments.push_back(assignment);
    return answer(CommandResultCode::kDone, "SET_PARAMETER: staged " + assignment);
  }
  CommandReply reply = change_model(r, assignment, {});
  if (reply.pending && passes_to_fc) fc_assignments_.push_back(assignment);
  return reply;
}

CommandReply CommandHandler::set_reference_program(const CommandRequest& r) {
  BenchCommand c;
  c.id = r.id;
  c.kind = BenchCommandKind::kSetReferenceProgram;
  try {
    c.reference = decode_step_reference(r.text);
  } catch (const std::invalid_argument& e) {
    return answer(CommandResultCode::kInvalid, std::string("SET_REFERENCE_PROGRAM: ") + e.what());
  }
  const double limits[] = {config_.can.rc_max_tilt_deg, config_.can.rc_max_tilt_deg,
                           config_.can.rc_max_yaw_deg};
  const char* axes[] = {"pitch", "roll", "yaw"};
  for (std::size_t a = 0; a < 3; ++a) {
    const ReferenceShape& s = c.reference.axes[a];
    double peak = std::abs(s.offset_deg) + std::abs(s.amplitude_deg);
    for (std::size_t i = 0; i < s.script_points; ++i)
      peak = std::max(peak, std::abs(s.script_deg[i]));
    if (peak > limits[a]) {
      return answer(CommandResultCode::kInvalid, std::string("SET_REFERENCE_PROGRAM: ") + axes[a] +
                                                     " reaches " + number_text(peak) +
                                                     " deg, beyond the stick range +/-" +
                                                     number_text(limits[a]) + " deg");
    }
  }
  if (c.reference.altitude_m > 500.0) {
    return answer(CommandResultCode::kInvalid, "SET_REFERENCE_PROGRAM: altitude " +
                                                   number_text(c.reference.altitude_m) +
                                                   " m is beyond 500 m");
  }
  return to_realtime(c, "SET_REFERENCE_PROGRAM");
}

CommandReply CommandHandler::clear_fault(const CommandRequest& r) {
  BenchCommand c;
  c.id = r.id;
  c.kind = BenchCommandKind::kClearFault;
  if (r.name == "all") {
    c.fault.all = true;
  } else if (const std::optional<FaultKind> kind = fault_kind_from_name(r.name)) {
    c.fault.kind = *kind;
  } else {
    return answer(CommandResultCode::kInvalid,
                  "CLEAR_FAULT: name '" + r.name +
                      "' is not \"all\" nor a fault; the faults: " + fault_names());
  }
  return to_realtime(c, "CLEAR_FAULT");
}

CommandHandler::CommandHandler(ConfigTree tree, const BenchConfig& config, RealtimeBench& bench,
                               BenchPump& pump, RecordingSettings recording)
    : tree_(std::move(tree)),
      initial_tree_(tree_),
      config_(config),
      bench_(bench),
      pump_(pump),
      recording_(std::move(recording)) {}

CommandReply CommandHandler::to_realtime(const BenchCommand& command, const std::string& what) {
  if (!bench_.commands().try_push(command)) {
    return answer(CommandResultCode::kRefused,
                  what + ": the real-time command queue is full; retry");
  }
  CommandReply r;
  r.pending = true;
  return r;
}

CommandReply CommandHandler::change_model(const CommandRequest& request,
                                          const std::string& assignment,
                                          const std::vector<std::string>& more) {
  const std::string what = command_kind_name(request.kind);
  ConfigTree next = tree_;
  try {
    const std::string origin = "command " + std::to_string(request.id) + " (" + what + ")";
    if (!assignment.empty()) next.apply_assignment(assignment, origin);
    for (const std::string& a : more) next.apply_assignment(a, origin);
  } catch (const std::exception& e) {
    return answer(CommandResultCode::kInvalid, e.what());
  }
  return install_model(request, std::move(next));
}

CommandReply CommandHandler::install_model(const CommandRequest& request, ConfigTree next) {
  const std::string what = command_kind_name(request.kind);
  BenchConfig next_config;
  try {
    next_config = build_bench_config(next);
  } catch (const std::exception& e) {
    return answer(CommandResultCode::kInvalid, e.what());
  }
  std::unique_ptr<VehicleSimulation> simulation;
  try {
    simulation = std::make_unique<VehicleSimulation>(next_config);
  } catch (const std::exception& e) {
    return answer(CommandResultCode::kInvalid, what + ": " + e.what());
  }
  // The kSetModel command must find room, or the model would be adopted behind a refusal. This
  // thread is the queue's only producer: room now is room at the push below.
  if (bench_.commands().size_approx() >= bench_.commands().capacity()) {
    return answer(CommandResultCode::kRefused,
                  what + ": the real-time command queue is full; retry");
  }
  if (!bench_.install_simulation(std::move(simulation))) {
    return answer(CommandResultCode::kRefused,
                  what + ": the previous model change is not applied yet; retry");
  }
  tree_ = std::move(next);
  BenchCommand c;
  c.id = request.id;
  c.kind = BenchCommandKind::kSetModel;
  return to_realtime(c, what);
}

CommandReply CommandHandler::handle(const CommandRequest& r) {
  if (r.kind < 0 || r.kind >= kKindCount) {
    return answer(CommandResultCode::kInvalid, "unknown command kind " + std::to_string(r.kind) +
                                                   " (0.." + std::to_string(kKindCount - 1) + ")");
  }
  const std::string what = command_kind_name(r.kind);
  BenchCommand c;
  c.id = r.id;
  switch (static_cast<CommandKindCode>(r.kind)) {
    case CommandKindCode::kReset: {
      c.kind = BenchCommandKind::kReset;
      CommandReply reply = to_realtime(c, what);
      if (reply.pending) {
        paused_ = false;   // a reset ends a pause (realtime_bench.cpp)
        staging_.reset();  // and a staging left open (a runner gone between begin and commit)
      }
      return reply;
    }
    case CommandKindCode::kArm:
      if (paused_)
        return answer(CommandResultCode::kRefused, "ARM: the bench is paused; RESUME first");
      c.kind = BenchCommandKind::kArm;
      return to_realtime(c, what);
    case CommandKindCode::kDisarm:
      c.kind = BenchCommandKind::kDisarm;
      return to_realtime(c, what);
    case CommandKindCode::kSetReference: {
      const double tilt = config_.can.rc_max_tilt_deg;
      const double yaw = config_.can.rc_max_yaw_deg;
      const char* names[] = {"pitch", "roll", "yaw", "altitude"};
      const double limits[] = {tilt, tilt, yaw, 500.0};
      for (int i = 0; i < 4; ++i) {
        const double v = r.values[static_cast<std::size_t>(i)];
        const bool ok =
            std::isfinite(v) && (i < 3 ? std::abs(v) <= limits[i] : v >= 0.0 && v <= limits[i]);
        if (!ok) {
          return answer(CommandResultCode::kInvalid,
                        "SET_REFERENCE: values[" + std::to_string(i) + "] (" + names[i] +
                            ") = " + number_text(v) + " is outside " +
                            (i < 3 ? "+/-" + number_text(limits[i]) + " deg (the stick range)"
                                   : std::string("[0, 500] m")));
        }
      }
      c.kind = BenchCommandKind::kSetReference;
      for (std::size_t i = 0; i < 4; ++i) c.values[i] = r.values[i];
      return to_realtime(c, what);
    }
    case CommandKindCode::kSetRcProfile:
      if (r.text != "config" && r.text != "mission") {
        return answer(CommandResultCode::kInvalid,
                      "SET_RC_PROFILE: text '" + r.text +
                          "' is not a profile; use \"config\" or \"mission\"");
      }
      c.kind = BenchCommandKind::kSetRcProfile;
      c.profile = r.text == "mission" ? 1 : 0;
      return to_realtime(c, what);
    case CommandKindCode::kSetDisturbance: {
      if (r.name != "pitch" && r.name != "roll" && r.name != "yaw") {
        return answer(CommandResultCode::kInvalid, "SET_DISTURBANCE: name '" + r.name +
                                                       "' is not an axis; use pitch, roll or yaw");
      }
      const std::string key = "disturbance.sine." + r.name + ".";
      return change_model(r, key + "amplitude_rad_s2=" + number_text(r.values[0]),
                          {key + "frequency_rad_s=" + number_text(r.values[1]),
                           key + "phase_rad=" + number_text(r.values[2])});
    }
    case CommandKindCode::kSetPerturbation:
      if (r.name.empty() || r.name.find('=') != std::string::npos) {
        return answer(CommandResultCode::kInvalid,
                      "SET_PERTURBATION: name must be a key under perturbation., e.g. "
                      "effectiveness_delta.yaw");
      }
      return change_model(r, "perturbation." + r.name + "=" + number_text(r.values[0]), {});
    case CommandKindCode::kPause: {
      c.kind = BenchCommandKind::kPause;
      CommandReply reply = to_realtime(c, what);
      if (reply.pending) paused_ = true;
      return reply;
    }
    case CommandKindCode::kResume: {
      c.kind = BenchCommandKind::kResume;
      CommandReply reply = to_realtime(c, what);
      if (reply.pending) paused_ = false;
      return reply;
    }
    case CommandKindCode::kStartRecording: {
      if (!r.text.empty()) {
        return answer(CommandResultCode::kInvalid,
                      "START_RECORDING: the bench chooses the run folder (recording.dir); leave "
                      "text empty");
      }
      const std::string now = pump_.recording_path();
      if (!now.empty()) return answer(CommandResultCode::kRefused, "already recording into " + now);
      RecordingRequest q;
      q.base_dir = recording_.base_dir;
      q.bench_id = recording_.bench_id;
      q.bus = recording_.bus;
      q.config_lines = recording_.config_lines;
      q.meta = recording_.meta;
      pump_.start_recording(std::move(q));
      return answer(CommandResultCode::kDone, "recording starts into " + recording_.base_dir);
    }
    case CommandKindCode::kStopRecording: {
      const std::string now = pump_.recording_path();
      if (now.empty()) return answer(CommandResultCode::kRefused, "not recording");
      pump_.stop_recording({{"ended", "STOP_RECORDING"}});
      return answer(CommandResultCode::kDone, "recording into " + now + " stops");
    }
    case CommandKindCode::kShutdown:
      c.kind = BenchCommandKind::kShutdown;
      return to_realtime(c, what);
    case CommandKindCode::kInjectFault:
      return inject_fault(r);
    case CommandKindCode::kClearFault:
      return clear_fault(r);
    case CommandKindCode::kSetParameter:
      return set_parameter(r);
    case CommandKindCode::kSetReferenceProgram:
      return set_reference_program(r);
    case CommandKindCode::kAdvance: {
      const double seconds = r.values[0];
      if (!std::isfinite(seconds) || seconds <= 0.0 || seconds > 3600.0) {
        return answer(CommandResultCode::kInvalid,
                      "ADVANCE: values[0] = " + number_text(seconds) + " s is outside (0, 3600] s");
      }
      if (!config_.realtime.lockstep) {
        return answer(CommandResultCode::kRefused,
                      "ADVANCE: this bench runs in real time (serve --lockstep for lockstep)");
      }
      c.kind = BenchCommandKind::kAdvance;
      c.values[0] = seconds;
      return to_realtime(c, what);
    }
  }
  return answer(CommandResultCode::kInvalid, "unhandled command");
}

}  // namespace hilbench::server
