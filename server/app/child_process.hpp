#pragma once
// A child process that cannot outlive hilbench: started with vfork/exec (nothing of the parent
// is copied), it gets SIGTERM when the parent dies (PR_SET_PDEATHSIG, kill -9 of hilbench
// included), and stop() ends it with SIGTERM, then SIGKILL after a grace period, and reaps it.
// The destructor stops it.
#include <sys/types.h>

#include <string>
#include <vector>

namespace hilbench::server {

class ChildProcess {
 public:
  /// Starts argv[0] (a path) with its output appended to log_path ("" = inherit). Throws
  /// std::runtime_error naming the program when it cannot be started; when it cannot be
  /// executed, the child writes "hilbench: cannot execute PROGRAM: REASON" there and exits 127.
  ChildProcess(const std::vector<std::string>& argv, const std::string& log_path);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// True while it runs (reaps it when it has exited).
  bool running();
  /// SIGTERM, wait up to grace_s, then SIGKILL; returns the exit status text.
  std::string stop(double grace_s = 2.0);
  /// SIGKILL now (fault injection).
  void kill_now();
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int status_ = 0;
  bool reaped_ = false;
};

}  // namespace hilbench::server
