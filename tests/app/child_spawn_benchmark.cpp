// What starting a child process costs the parent's memory: `hilbench serve --fc` starts hexa-fc
// (and restarts it per campaign run) from a process whose memory is locked (mlockall) while its
// real-time thread runs. Prints, for ChildProcess (vfork + exec) and for plain fork + exec as a
// baseline, how long the start took in the parent and how many page faults the parent then takes
// rewriting its memory once (what the real-time thread would meet page by page).
//
//   child_spawn_benchmark [MEGABYTES]     (default 256; run as root for mlockall to apply)
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "child_process.hpp"

namespace {

using Clock = std::chrono::steady_clock;

long minor_faults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

struct Cost {
  double start_ms;
  long faults_after;
  double rewrite_ms;
};

template <typename Start>
Cost measure(std::vector<char>& memory, Start start) {
  const auto t0 = Clock::now();
  start();
  const auto t1 = Clock::now();
  const long f0 = minor_faults();
  for (std::size_t i = 0; i < memory.size(); i += 4096) ++memory[i];
  const auto t2 = Clock::now();
  return {std::chrono::duration<double, std::milli>(t1 - t0).count(), minor_faults() - f0,
          std::chrono::duration<double, std::milli>(t2 - t1).count()};
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t megabytes = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 256;
  const bool locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  std::vector<char> memory(megabytes << 20, 1);  // touched: resident (and locked)
  const std::vector<std::string> argv_true = {"/bin/true"};
  std::printf("parent: %zu MB touched, mlockall %s\n", megabytes, locked ? "applied" : "refused");
  for (int round = 0; round < 3; ++round) {
    const Cost child = measure(memory, [&] {
      hilbench::server::ChildProcess p(argv_true, "");
      while (p.running()) usleep(1000);
    });
    const Cost forked = measure(memory, [] {
      const pid_t pid = fork();
      if (pid == 0) {
        execl("/bin/true", "/bin/true", static_cast<char*>(nullptr));
        _exit(127);
      }
      waitpid(pid, nullptr, 0);
    });
    std::printf(
        "ChildProcess (vfork): start+exit %.2f ms, then %ld page faults (%.1f ms) rewriting; "
        "fork: start+exit %.2f ms, then %ld page faults (%.1f ms)\n",
        child.start_ms, child.faults_after, child.rewrite_ms, forked.start_ms, forked.faults_after,
        forked.rewrite_ms);
  }
  return 0;
}
