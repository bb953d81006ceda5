#include "owned_flight_controller.hpp"

#include <chrono>
#include <filesystem>

namespace hilbench::server {

OwnedFlightController::OwnedFlightController(std::vector<std::string> base_argv, bool takes_config)
    : base_argv_(std::move(base_argv)), takes_config_(takes_config) {
  supervisor_ = std::thread([this] { supervise(); });
}

OwnedFlightController::~OwnedFlightController() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  changed_.notify_all();
  supervisor_.join();
}

std::string OwnedFlightController::restart(const std::vector<std::string>& assignments) {
  if (!assignments.empty() && !takes_config_) {
    return describe() +
           " is not hexa-fc: it brings its own parameters, and the bench cannot "
           "start it with " +
           assignments.front();
  }
  std::unique_lock lock(mutex_);
  request_ = assignments;
  outcome_.reset();
  changed_.notify_all();
  changed_.wait(lock, [this] { return outcome_.has_value(); });
  if (outcome_->empty()) running_ = assignments;
  return *outcome_;
}

bool OwnedFlightController::running() {
  std::lock_guard lock(mutex_);
  return pid_ > 0;
}

std::string OwnedFlightController::describe() const {
  std::lock_guard lock(mutex_);
  return std::filesystem::path(base_argv_.front()).filename().string() +
         (pid_ > 0 ? " (pid " + std::to_string(pid_) + ")" : std::string());
}

std::string OwnedFlightController::start_now(const std::vector<std::string>& assignments) {
  if (child_) child_->stop(2.0);
  child_.reset();
  std::vector<std::string> argv = base_argv_;
  for (const std::string& a : assignments) argv.insert(argv.end(), {"--set", a});
  try {
    child_ = std::make_unique<ChildProcess>(argv, "");
  } catch (const std::exception& e) {
    return e.what();
  }
  // A bad configuration makes hexa-fc exit at once (its message is on stderr): say so now rather
  // than let the run wait for an arming that cannot come.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  if (!child_->running()) {
    const std::string status = child_->stop(0.0);
    child_.reset();
    return base_argv_.front() + " " + status + " at start (its messages are on the bench's stderr)";
  }
  return "";
}

void OwnedFlightController::supervise() {
  std::unique_lock lock(mutex_);
  while (true) {
    // Every 50 ms, or at once on a request: notice a process that has exited (before an
    // fc_restart would take it for alive and send RestartNode to nobody).
    changed_.wait_for(lock, std::chrono::milliseconds(50),
                      [this] { return quit_ || request_.has_value(); });
    if (quit_) break;
    if (request_) {
      const std::vector<std::string> assignments = std::move(*request_);
      request_.reset();
      lock.unlock();
      const std::string outcome = start_now(assignments);
      lock.lock();
      pid_ = child_ ? static_cast<int>(child_->pid()) : -1;
      outcome_ = outcome;
      changed_.notify_all();
    } else if (child_ && !child_->running()) {
      pid_ = -1;
    }
  }
  lock.unlock();
  if (child_) child_->stop(2.0);
}

}  // namespace hilbench::server
