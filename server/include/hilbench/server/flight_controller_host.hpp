#pragma once
// A flight-controller process the bench owns (`hilbench serve --fc PROGRAM`). Its configuration
// is the bench's startup configuration plus the flight controller's keys a campaign run sets
// (SET_PARAMETER controller.* / failsafe.*): the command handler stages them, and the next
// fc_restart applies them by starting the process again, as firmware applies its stored
// parameters at boot. One owner: the command thread (CommandHandler) calls it; nothing here runs
// on the real-time thread.
#include <string>
#include <vector>

namespace hilbench::server {

/// True for the keys that configure the flight controller rather than the bench's model
/// (controller.*, failsafe.*): only a bench that owns its flight controller takes them.
bool flight_controller_key(const std::string& key);
/// True for every key hexa-fc reads: its own (flight_controller_key) and the bench's model keys
/// it designs on, as firmware parameters would (vehicle.*: the mixer's geometry and rotor
/// constants; sensors.*: the IMU rate it counts samples at, the magnetometer's field). A bench
/// that owns hexa-fc passes a run's keys of these to it; bench.seed, disturbance.* and
/// perturbation.* (the plant's deviation from nominal) stay the bench's alone.
bool flight_controller_reads(const std::string& key);

class FlightControllerHost {
 public:
  virtual ~FlightControllerHost() = default;
  /// The assignments ("key=value", after the startup configuration's) the process now runs with.
  virtual const std::vector<std::string>& running_assignments() const = 0;
  /// Stops the process and starts it with `assignments`; "" when it runs, else what went wrong.
  virtual std::string restart(const std::vector<std::string>& assignments) = 0;
  /// False for a program other than hexa-fc: it brings its own parameters and takes no keys.
  virtual bool takes_config() const = 0;
  /// False when the process has exited (fc_restart then starts it again).
  virtual bool running() = 0;
  /// What it is, for messages: "hexa-fc (pid 1234)".
  virtual std::string describe() const = 0;
};

}  // namespace hilbench::server
