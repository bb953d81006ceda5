#include "hilbench/server/campaign/campaign_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "hilbench/dds_types/Command.h"
#include "hilbench/server/campaign/campaign_report.hpp"
#include "hilbench/server/campaign/checks.hpp"
#include "hilbench/server/campaign/junit_xml.hpp"
#include "hilbench/server/campaign/realtime_validity.hpp"
#include "hilbench/server/campaign/results_store.hpp"
#include "hilbench/server/campaign/sha256_file.hpp"
#include "hilbench/server/command_handler.hpp"
#include "hilbench/server/utc_time.hpp"

namespace hilbench::server::campaign {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kCommandAdvance = hilbench::COMMAND_ADVANCE;

Clock::duration wall(double seconds) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}
constexpr const char* kAxes[] = {"pitch", "roll", "yaw"};

void flatten(const YAML::Node& node, const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>& out) {
  if (node.IsMap()) {
    for (const auto& item : node) {
      flatten(item.second,
              prefix.empty() ? item.first.Scalar() : prefix + "." + item.first.Scalar(), out);
    }
  } else if (node.IsScalar()) {
    out.emplace_back(prefix, node.Scalar());
  } else if (node.IsSequence()) {
    std::string text = "[";
    for (std::size_t i = 0; i < node.size(); ++i) text += (i ? "," : "") + node[i].Scalar();
    out.emplace_back(prefix, text + "]");
  }
}

/// A bench that stopped announcing itself or answering: its run goes back to the queue.
struct BenchLost : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// The bench fell behind real time during the run (realtime_validity.hpp): run it again.
struct FellBehind : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// The run cannot go on (a command refused, the flight controller not arming): kError.
struct RunError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class RunExecution {
 public:
  RunExecution(const CampaignSpec& campaign, const RunPlan& plan, BenchClient& client,
               const RunnerOptions& options, std::string bench,
               const std::function<void(const std::string&)>& progress)
      : campaign_(campaign),
        plan_(plan),
        client_(client),
        options_(options),
        bench_(std::move(bench)),
        progress_(progress) {}

  /// Carries the run out and judges it; BenchLost when the bench went away.
  RunResult execute(RunResult r);

 private:
  /// The command, answered and accepted: else BenchLost (no answer, the bench not heard) or
  /// RunError (refused; or no answer from a bench still heard within timeout_s, when given:
  /// slow, not gone).
  CommandAnswer must(int kind, const std::string& what, const std::string& name = {},
                     const std::array<double, 6>& values = {}, const std::string& text = {},
                     double timeout_s = 0.0);
  void alive() const;
  void sleep_until(Clock::time_point t) const;
  /// Until bench time base_s + offset_s: a real-time bench keeps pace with the wall clock, so
  /// by the wall clock from wall_base; a lockstep bench by ADVANCE.
  void wait_until(double base_s, Clock::time_point wall_base, double offset_s);
  /// Lockstep: ADVANCE by seconds of bench time (at least one physics tick's worth).
  void advance(double seconds);
  /// Real time: waits for the timing window that covers end_s, then FellBehind when the bench
  /// was late over [from_s, end_s]; a note says how late it was either way.
  void judge_real_time(double from_s, double end_s);
  /// > 0 from the run's first fault on (faults may last to its end): lockstep advances in slices
  /// this long.
  double fault_slice_s_ = 0.0;

  const CampaignSpec& campaign_;
  const RunPlan& plan_;
  BenchClient& client_;
  const RunnerOptions& options_;
  std::string bench_;
  const std::function<void(const std::string&)>& progress_;
  double bench_now_s_ = 0.0;  ///< the bench time of the latest answer (lockstep: the bench's now)

 public:
  std::vector<std::string> notes_;  ///< for the run's notes
};

void RunExecution::alive() const {
  const std::optional<BenchAnnouncement> b = client_.bench(bench_);
  if (!b || b->heard_ago_s > options_.bench_lost_s) {
    throw BenchLost("bench " + bench_ + " not heard for " +
                    std::to_string(b ? b->heard_ago_s : options_.bench_lost_s) + " s");
  }
}

void RunExecution::sleep_until(Clock::time_point t) const {
  while (Clock::now() < t) {
    alive();
    std::this_thread::sleep_for(
        std::min<Clock::duration>(t - Clock::now(), std::chrono::milliseconds(50)));
  }
}

void RunExecution::advance(double seconds) {
  if (seconds < 1e-4) return;
  // A lockstep bench may run slower than real time (it waits for the flight controller): allow
  // lockstep_slowdown times the advance, then call the run an error rather than the bench lost.
  const CommandAnswer a =
      must(kCommandAdvance, "ADVANCE " + std::to_string(seconds) + " s", {}, {seconds}, {},
           options_.command_timeout_s + options_.lockstep_slowdown * seconds);
  if (const std::size_t at = a.message.find("to t = "); at != std::string::npos) {
    bench_now_s_ = std::strtod(a.message.c_str() + at + 7, nullptr);
  }
}

void RunExecution::wait_until(double base_s, Clock::time_point wall_base, double offset_s) {
  if (options_.lockstep) {
    const double target_s = base_s + offset_s;
    if (fault_slice_s_ <= 0.0) {
      advance(target_s - bench_now_s_);
      return;
    }
    // After a fault, in slices: a lockstep bench waits for the flight controller only on its
    // control steps, and with those gone (IMU silence) it would run ahead of it, hearing its
    // failsafe late in bench time. Held between slices, it lets the flight controller catch up.
    while (target_s - bench_now_s_ >= 1e-4) {
      advance(std::min(fault_slice_s_, target_s - bench_now_s_));
    }
  } else {
    sleep_until(wall_base + wall(offset_s));
  }
}

void RunExecution::judge_real_time(double from_s, double end_s) {
  const auto deadline = Clock::now() + wall(options_.realtime_window_wait_s);
  RealtimeValidity v =
      judge_realtime(client_.realtime_windows(bench_), from_s, end_s, options_.max_lateness_ms);
  while (!v.covered && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    v = judge_realtime(client_.realtime_windows(bench_), from_s, end_s, options_.max_lateness_ms);
  }
  if (!v.on_time) throw FellBehind("bench " + bench_ + ": " + v.reason);
  char text[200];
  std::snprintf(text, sizeof text, "latest physics tick %.2f ms after its deadline (limit %g ms)",
                v.worst_wake_ms, options_.max_lateness_ms);
  notes_.push_back("bench " + bench_ + " kept real time over the run: " + text +
                   (v.covered ? "" : "; no timing statistics came for the run's last second"));
}

CommandAnswer RunExecution::must(int kind, const std::string& what, const std::string& name,
                                 const std::array<double, 6>& values, const std::string& text,
                                 double timeout_s) {
  const CommandAnswer a = client_.command(bench_, kind, name, values, text,
                                          timeout_s > 0.0 ? timeout_s : options_.command_timeout_s);
  if (!a.answered) {
    alive();  // throws when the bench is gone
    if (timeout_s > 0.0) throw RunError(what + ": " + a.message + " (the bench is still heard)");
    throw BenchLost(what + ": " + a.message);
  }
  if (!a.accepted) throw RunError(what + " refused by bench " + bench_ + ": " + a.message);
  bench_now_s_ = std::max(bench_now_s_, a.bench_time_s);
  return a;
}

RunResult RunExecution::execute(RunResult r) {
  const RunSpec& run = *plan_.spec;
  client_.start_capture(bench_);
  must(hilbench::COMMAND_RESET, "RESET");
  must(hilbench::COMMAND_CLEAR_FAULT, "CLEAR_FAULT all", "all");
  // The run's configuration: the startup one with the run's keys, staged and applied together
  // ("commit" checks the rules between keys: a compensator's f_l above its f_s whichever is set
  // first).
  must(hilbench::COMMAND_SET_PARAMETER, "SET_PARAMETER begin", {}, {}, "begin");
  for (const auto& [key, value] : run_parameters(campaign_, plan_)) {
    // As written, in text: a number through a double would lose digits (seeds are integers).
    // A bench that owns its flight controller stages controller.* / failsafe.* keys for the
    // restart below; any other bench refuses them (the run is then an error, never a pass).
    must(hilbench::COMMAND_SET_PARAMETER, "SET_PARAMETER " + key + "=" + value, key, {}, value);
  }
  must(hilbench::COMMAND_SET_PARAMETER, "SET_PARAMETER commit (the run's configuration)", {}, {},
       "commit");
  // Level, at the altitude the pilot has, until the first step: not the configured signals
  // (a flight controller that arms on the switch at once would fly them while it settles).
  must(hilbench::COMMAND_SET_REFERENCE_PROGRAM, "SET_REFERENCE_PROGRAM (level)", {}, {},
       encode_step_reference(StepReference{}));
  // The flight controller starts afresh too (uavcan.protocol.RestartNode, the fc_restart
  // action; on a bench that owns it and has staged keys, a new process with them): its
  // estimator and integrators would otherwise carry the previous run over (after a crash, a
  // tilted estimate flies the next run away). A bench that cannot restart it says so in a note.
  {
    const CommandAnswer a = client_.command(bench_, hilbench::COMMAND_INJECT_FAULT, "fc_restart",
                                            {}, {}, options_.command_timeout_s);
    if (!a.answered) alive();
    if (a.answered && !a.accepted) {
      notes_.push_back("the flight controller was not restarted before the run: " + a.message);
    }
    if (a.accepted) wait_until(a.bench_time_s, Clock::now(), options_.fc_restart_s);
  }
  // The switch low for a few RC frames, then high: the rising edge a flight controller
  // restarted (RestartNode) since its last arming needs (vehicle_bus_side.cpp).
  must(hilbench::COMMAND_DISARM, "DISARM (before ARM)");
  wait_until(bench_now_s_, Clock::now(), 0.1);
  const CommandAnswer armed = must(hilbench::COMMAND_ARM, "ARM");
  // The flight controller takes over once it sees the arm switch: wait for its armed report
  // (a lockstep bench runs meanwhile in 0.1 s advances, arm_timeout_s of bench time at most).
  const auto arm_deadline = Clock::now() + wall(options_.arm_timeout_s);
  const double arm_limit_s = armed.bench_time_s + options_.arm_timeout_s;
  while (true) {
    const RunTelemetry t = client_.capture(bench_);
    const bool fc_armed = std::any_of(
        t.attitude.begin(), t.attitude.end(),
        [&](const AttitudeSample& s) { return s.t_s >= armed.bench_time_s && s.fc_armed; });
    if (fc_armed) break;
    const bool late = options_.lockstep ? bench_now_s_ > arm_limit_s : Clock::now() > arm_deadline;
    if (late) {
      throw RunError("the flight controller did not report armed within " +
                     std::to_string(options_.arm_timeout_s) + " s of ARM (is it running on bench " +
                     bench_ + "'s bus?)");
    }
    alive();
    if (options_.lockstep) advance(0.1);
    std::this_thread::sleep_for(std::chrono::milliseconds(options_.lockstep ? 20 : 50));
  }
  wait_until(bench_now_s_, Clock::now(), options_.settle_s);

  std::vector<StepTiming> timings;
  for (const StepSpec& step : run.steps) {
    progress_("step " + step.name);
    for (const auto& [axis, d] : step.disturbance) {
      must(hilbench::COMMAND_SET_DISTURBANCE, "SET_DISTURBANCE " + std::string(kAxes[axis]),
           kAxes[axis], {d.amplitude_rad_s2, d.frequency_rad_s, d.phase_rad});
    }
    for (const auto& [key, value] : step.perturbation) {
      must(hilbench::COMMAND_SET_PERTURBATION, "SET_PERTURBATION " + key, key, {value});
    }
    const CommandAnswer started =
        must(hilbench::COMMAND_SET_REFERENCE_PROGRAM, "SET_REFERENCE_PROGRAM of step " + step.name,
             {}, {}, encode_step_reference(step.reference));
    const Clock::time_point wall_start = Clock::now();
    StepTiming timing;
    // The bench names the tick that applied the references ("... from t = <s> s"); the ack's
    // stamp, a little later, stands in for it when a bench does not.
    timing.start_s = started.bench_time_s;
    if (const std::size_t at = started.message.find("from t = "); at != std::string::npos) {
      timing.start_s = std::strtod(started.message.c_str() + at + 9, nullptr);
    }
    // Fault actions in time order: inject at at_s, clear after duration_s.
    struct Action {
      double at_s;
      bool inject;
      const FaultSpec* fault;
    };
    std::vector<Action> actions;
    for (const FaultSpec& f : step.faults) {
      actions.push_back({f.at_s, true, &f});
      if (f.duration_s) actions.push_back({f.at_s + *f.duration_s, false, &f});
    }
    std::stable_sort(actions.begin(), actions.end(),
                     [](const Action& a, const Action& b) { return a.at_s < b.at_s; });
    for (const Action& a : actions) {
      if (a.at_s >= step.duration_s) continue;  // cleared with the run
      wait_until(timing.start_s, wall_start, a.at_s);
      const std::string name(fault_info(a.fault->kind).name);
      if (a.inject) {
        must(hilbench::COMMAND_INJECT_FAULT, "INJECT_FAULT " + name, name, a.fault->values,
             a.fault->target);
        fault_slice_s_ = options_.lockstep_fault_slice_s;
      } else {
        must(hilbench::COMMAND_CLEAR_FAULT, "CLEAR_FAULT " + name, name);
      }
    }
    wait_until(timing.start_s, wall_start, step.duration_s);
    for (const FaultSpec& f : step.faults) {
      const std::optional<double> at = client_.event_time(
          bench_, "fault_injected", std::string(fault_info(f.kind).name), timing.start_s);
      timing.fault_at_s.push_back(at ? *at : -1.0);
    }
    timings.push_back(timing);
  }
  // The last samples are on their way (best effort, a few ms): wait a little before judging.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  // Leave the bench disarmed and clean. A bench that does not answer now may have gone during
  // the last seconds of the run, before bench_lost_s showed it: its telemetry may be cut short,
  // so the run is not judged on it but goes back to the queue.
  must(hilbench::COMMAND_CLEAR_FAULT, "CLEAR_FAULT all (after the run)", "all");
  must(hilbench::COMMAND_DISARM, "DISARM (after the run)");
  if (!options_.lockstep && options_.max_lateness_ms > 0.0) {
    const double end_s =
        timings.empty() ? bench_now_s_ : timings.back().start_s + run.steps.back().duration_s;
    judge_real_time(armed.bench_time_s, end_s);
  }
  // The steps' starts: the reference program changed there (no interpolation across them).
  std::vector<double> breaks_s;
  for (const StepTiming& st : timings) breaks_s.push_back(st.start_s);
  std::sort(breaks_s.begin(), breaks_s.end());
  const RunTelemetry telemetry = client_.capture(bench_, breaks_s);
  client_.stop_capture(bench_);

  bool all = true;
  for (std::size_t i = 0; i < run.steps.size(); ++i) {
    std::vector<CheckVerdict> verdicts;
    r.steps.push_back(evaluate_step(run.steps[i], timings[i], telemetry, verdicts));
    for (CheckVerdict& v : verdicts) {
      all = all && v.passed;
      r.checks.push_back(std::move(v));
    }
  }
  const fs::path folder = fs::path(options_.out_dir) / r.run_folder;
  fs::create_directories(folder);
  write_telemetry_csv((folder / "telemetry.csv").string(), telemetry);
  if (options_.after_run) options_.after_run(fs::absolute(folder).string());
  r.status = all ? RunStatus::kPassed : RunStatus::kFailed;
  for (std::string& n : notes_) r.notes.push_back(std::move(n));
  return r;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> run_parameters(const CampaignSpec& campaign,
                                                                const RunPlan& plan) {
  std::vector<std::pair<std::string, std::string>> out;
  flatten(campaign.defaults, "", out);
  flatten(plan.spec->set, "", out);
  for (const std::string& a : plan.assignments) {
    const std::size_t eq = a.find('=');
    out.emplace_back(a.substr(0, eq), a.substr(eq + 1));
  }
  const bool seeded =
      std::any_of(out.begin(), out.end(), [](const auto& kv) { return kv.first == "bench.seed"; });
  if (!seeded) out.emplace_back("bench.seed", std::to_string(plan.seed));
  // Keys that do not change the bench's model (the run's duration, its settle time) are the
  // runner's, not the bench's: bench.duration_s is the sum of the steps here.
  out.erase(std::remove_if(out.begin(), out.end(),
                           [](const auto& kv) {
                             return kv.first == "bench.duration_s" ||
                                    kv.first == "bench.settle_time_s";
                           }),
            out.end());
  return out;
}

std::vector<std::string> keys_a_bench_cannot_set(const CampaignSpec& campaign) {
  std::vector<std::string> bad;
  for (const RunPlan& plan : expand_runs(campaign)) {
    if (plan.sweep_index > 0) continue;  // every member of a sweep sets the same keys
    std::string keys;
    for (const auto& [key, value] : run_parameters(campaign, plan)) {
      if (!bench_may_set(key) && !flight_controller_key(key))
        keys += (keys.empty() ? "" : ", ") + key;
    }
    std::string why;
    if (!keys.empty()) {
      why = "sets " + keys +
            ", which are neither the bench's model (a running bench changes vehicle.*, "
            "sensors.*, disturbance.*, perturbation.* and bench.seed) nor the flight "
            "controller's (controller.*, failsafe.*: a bench started with --fc restarts its "
            "flight controller with them); start the bench and the flight controller with them";
    }
    if (plan.spec->steps.empty()) {
      why += std::string(why.empty() ? "" : "; ") +
             "has no steps (a run without steps is for hilbench sim, in lockstep)";
    }
    if (!why.empty()) {
      bad.push_back("run '" + plan.spec->name + "' (" + plan.spec->place.describe() + ") " + why);
    }
  }
  return bad;
}

CampaignRunner::CampaignRunner(const CampaignSpec& campaign, BenchClient& client,
                               RunnerOptions options)
    : campaign_(campaign), client_(client), options_(std::move(options)) {}

CampaignResult CampaignRunner::run() {
  const std::vector<RunPlan> plans = expand_runs(campaign_);
  fs::create_directories(options_.out_dir);

  // The benches: as given, each of which must be heard; or every bench heard.
  std::vector<std::string> benches = options_.bench_ids;
  if (benches.empty()) {
    if (!client_.wait_for_bench("", options_.bench_wait_s)) {
      throw std::runtime_error("no bench heard on DDS domain within " +
                               std::to_string(options_.bench_wait_s) +
                               " s (is hilbench serve running?)");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the others' next heartbeat
    std::string other;
    for (const BenchAnnouncement& b : client_.benches()) {
      if (b.lockstep == options_.lockstep) {
        benches.push_back(b.bench_id);
      } else {
        other += (other.empty() ? "" : ", ") + b.bench_id;
      }
    }
    if (benches.empty()) {
      throw std::runtime_error(
          std::string("no ") + (options_.lockstep ? "lockstep" : "real-time") + " bench heard (" +
          other + (options_.lockstep ? " run in real time" : " run in lockstep") + "; " +
          (options_.lockstep ? "drop --lockstep" : "add --lockstep") + ")");
    }
  } else {
    for (const std::string& id : benches) {
      const std::optional<BenchAnnouncement> b = client_.wait_for_bench(id, options_.bench_wait_s);
      if (!b) {
        throw std::runtime_error("bench '" + id + "' not heard on the DDS domain within " +
                                 std::to_string(options_.bench_wait_s) + " s");
      }
      if (b->lockstep != options_.lockstep) {
        throw std::invalid_argument(
            "bench '" + id + "' runs " +
            (b->lockstep ? "in lockstep: add --lockstep" : "in real time: drop --lockstep"));
      }
    }
  }

  CampaignResult header;
  header.campaign = campaign_.name;
  header.file = campaign_.file;
  header.file_sha256 = sha256_file_hex(campaign_.file);
  header.started_utc = utc_now("%Y-%m-%dT%H:%M:%SZ");
  const std::string store_path = (fs::path(options_.out_dir) / "campaign.sqlite").string();
  ResultsStore store = ResultsStore::create(store_path, header);

  std::mutex mutex;  // guards queue, results, store, done, in_flight
  std::condition_variable queue_changed;
  std::size_t in_flight = 0;  // runs a bench is carrying out (one may come back to the queue)
  std::deque<std::size_t> queue;
  for (std::size_t i = 0; i < plans.size(); ++i) queue.push_back(i);
  std::vector<RunResult> results(plans.size());
  std::vector<bool> finished(plans.size(), false);
  std::vector<int> reruns(plans.size(), 0);  // after the bench fell behind
  std::size_t done = 0;

  auto report = [&](const RunResult& r, const std::string& what) {
    if (!options_.on_progress) return;
    RunnerProgress p;
    p.runs_done = done;
    p.runs_total = plans.size();
    p.run_id = r.run_id;
    p.bench_id = r.bench_id;
    p.what = what;
    options_.on_progress(p);
  };

  auto worker = [&](const std::string& bench) {
    while (true) {
      std::size_t index = 0;
      RunResult r;
      {
        std::unique_lock lock(mutex);
        // An empty queue is not the end while another bench runs a run it may lose.
        queue_changed.wait(lock, [&] { return !queue.empty() || in_flight == 0; });
        if (queue.empty()) break;
        ++in_flight;
        index = queue.front();
        queue.pop_front();
        const RunPlan& plan = plans[index];
        r = results[index];  // keeps the notes of an earlier attempt
        r.run_id = plan.run_id;
        r.base_run = plan.spec->name;
        r.sweep_index = plan.sweep_index;
        r.seed = plan.seed;
        r.parameters = plan.parameters;
        r.bench_id = bench;
        r.mode = options_.lockstep ? "lockstep" : "realtime";
        r.run_folder = "runs/" + plan.run_id;
        r.status = RunStatus::kRunning;
        r.started_unix_s =
            std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
                .count();
        r.steps.clear();
        r.checks.clear();
        store.mark_running(r);
        report(r, "started");
      }
      const auto t0 = Clock::now();
      const std::function<void(const std::string&)> step_progress = [&](const std::string& w) {
        std::lock_guard lock(mutex);
        report(r, w);
      };
      RunExecution exec(campaign_, plans[index], client_, options_, bench, step_progress);
      bool lost = false;
      bool again = false;
      try {
        r = exec.execute(r);
      } catch (const FellBehind& e) {
        client_.stop_capture(bench);
        if (reruns[index] < options_.realtime_reruns) {
          ++reruns[index];
          again = true;
          r.notes.push_back("run again (" + std::to_string(reruns[index]) + " of at most " +
                            std::to_string(options_.realtime_reruns) + "): " + e.what());
        } else {
          r.status = RunStatus::kError;
          r.error = std::string(e.what()) + " (run " + std::to_string(reruns[index] + 1) +
                    " times, behind every time: the host cannot hold real time)";
        }
      } catch (const BenchLost& e) {
        lost = true;
        client_.stop_capture(bench);
        r.notes.push_back("re-queued: bench " + bench + " lost during the run (" + e.what() + ")");
      } catch (const std::exception& e) {
        client_.stop_capture(bench);
        r.status = RunStatus::kError;
        r.error = e.what();
      }
      r.duration_wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
      std::lock_guard lock(mutex);
      --in_flight;
      queue_changed.notify_all();
      if (again || lost) {  // back to the queue, with the note that says why
        results[index] = r;
        store.add_note(r.run_id, r.notes.back());
        queue.push_front(index);
        report(r, lost ? "re-queued (" + r.notes.back() + ")" : r.notes.back());
        if (lost) break;  // this bench takes no more runs; one that fell behind may go on
        continue;
      }
      results[index] = r;
      finished[index] = true;
      ++done;
      store.record_run(r);
      report(r, run_status_name(r.status));
    }
  };

  std::vector<std::thread> threads;
  for (const std::string& b : benches) threads.emplace_back(worker, b);
  for (std::thread& t : threads) t.join();

  CampaignResult result = header;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    if (!finished[i]) {
      RunResult& r = results[i];
      r.run_id = plans[i].run_id;
      r.base_run = plans[i].spec->name;
      r.sweep_index = plans[i].sweep_index;
      r.seed = plans[i].seed;
      r.parameters = plans[i].parameters;
      r.status = RunStatus::kError;
      r.error = "no bench left to run it (every bench was lost)";
      store.record_run(r);
    }
    result.runs.push_back(results[i]);
  }
  ReportOptions ro;
  ro.out_dir = options_.out_dir;
  write_junit_xml((fs::path(options_.out_dir) / "junit.xml").string(), result);
  write_markdown_report((fs::path(options_.out_dir) / "report.md").string(), result, ro);
  write_html_report((fs::path(options_.out_dir) / "report.html").string(), result, ro);
  return result;
}

}  // namespace hilbench::server::campaign
