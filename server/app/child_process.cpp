#include "child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace hilbench::server {

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::string& log_path) {
  if (argv.empty()) throw std::runtime_error("no program to start");
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // (Set once: a local written after vfork() could be clobbered, -Wclobbered.)
  const int log_fd =
      log_path.empty() ? -1
                       : ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (!log_path.empty() && log_fd < 0) {
    throw std::runtime_error("cannot open " + log_path + ": " + std::strerror(errno));
  }
  // vfork, not fork: the child borrows the parent's memory until execv, so nothing is copied.
  // A fork of the bench (mlockall'd, a real-time thread running) copies its page tables and
  // makes every page copy-on-write, and the real-time thread then takes a page fault per page
  // it writes. Until execv the child therefore only makes system calls and reads what was built
  // before (no allocation, no stores to the parent's memory but errno).
  const std::string exec_failure = "hilbench: cannot execute " + argv[0];
  const pid_t parent = ::getpid();
  pid_ = ::vfork();
  if (pid_ < 0) throw std::runtime_error("vfork: " + std::string(std::strerror(errno)));
  if (pid_ == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl
    if (log_fd >= 0) {
      ::dup2(log_fd, STDOUT_FILENO);
      ::dup2(log_fd, STDERR_FILENO);
    }
    ::execv(args[0], args.data());
    const char* reason = ::strerrordesc_np(errno);  // a static string: no allocation, no locale
    auto put = [](const char* text) {
      [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, text, std::strlen(text));
    };
    put(exec_failure.c_str());
    if (reason != nullptr) {
      put(": ");
      put(reason);
    }
    put("\n");
    ::_exit(127);
  }
  if (log_fd >= 0) ::close(log_fd);
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !reaped_) stop(1.0);
}

bool ChildProcess::running() {
  if (pid_ <= 0 || reaped_) return false;
  const pid_t r = ::waitpid(pid_, &status_, WNOHANG);
  if (r == pid_) reaped_ = true;
  return !reaped_;
}

void ChildProcess::kill_now() {
  if (running()) ::kill(pid_, SIGKILL);
}

std::string ChildProcess::stop(double grace_s) {
  if (running()) {
    ::kill(pid_, SIGTERM);
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
    while (running() && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (running()) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status_, 0);
      reaped_ = true;
      return "killed after " + std::to_string(grace_s) + " s";
    }
  }
  if (WIFEXITED(status_)) return "exited " + std::to_string(WEXITSTATUS(status_));
  if (WIFSIGNALED(status_)) return std::string("ended by signal ") + ::strsignal(WTERMSIG(status_));
  return "ended";
}

}  // namespace hilbench::server
