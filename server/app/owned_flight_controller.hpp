#pragma once
// The flight-controller process `hilbench serve --fc PROGRAM` owns (FlightControllerHost):
// PROGRAM --bus BUS, and for hexa-fc the bench's own configuration (--config-dir, --overlay,
// --set: its firmware parameters) followed by a run's staged controller keys (--set each).
//
// One thread of its own starts and stops the process: PR_SET_PDEATHSIG ties a child to the
// thread that forked it, so forking from a DDS listener thread would tie hexa-fc's life to that
// thread's. restart() hands the request to that thread and waits for it (the command thread
// blocks for the stop, at most 2 s, and a 0.2 s check that the new process stays up).
// A fork copies the page tables: the real-time thread may take copy-on-write faults for a
// moment after it, which is why restarts come between runs (the campaign runner restarts the
// flight controller while the vehicle is disarmed on the ground).
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "hilbench/server/flight_controller_host.hpp"

namespace hilbench::server {

class OwnedFlightController final : public FlightControllerHost {
 public:
  /// base_argv: the program and the arguments every start gets; takes_config: the program is
  /// hexa-fc (it reads the bench's configuration keys), otherwise restart() refuses assignments.
  OwnedFlightController(std::vector<std::string> base_argv, bool takes_config);
  ~OwnedFlightController() override;
  OwnedFlightController(const OwnedFlightController&) = delete;
  OwnedFlightController& operator=(const OwnedFlightController&) = delete;

  const std::vector<std::string>& running_assignments() const override { return running_; }
  std::string restart(const std::vector<std::string>& assignments) override;
  bool running() override;
  bool takes_config() const override { return takes_config_; }
  std::string describe() const override;

 private:
  void supervise();
  std::string start_now(const std::vector<std::string>& assignments);

  const std::vector<std::string> base_argv_;
  const bool takes_config_;
  std::vector<std::string> running_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<std::vector<std::string>> request_;  ///< a restart for the supervisor
  std::optional<std::string> outcome_;               ///< its answer
  bool quit_ = false;
  std::unique_ptr<ChildProcess> child_;  ///< touched by the supervisor thread only
  int pid_ = -1;
  std::thread supervisor_;
};

}  // namespace hilbench::server
