// Crash safety of ResultsStore (results_store.hpp): a writer SIGKILLed inside an open
// transaction leaves the store loadable with exactly its last committed state, and writable
// again. Two writers are killed: raw SQL through libsqlite3 that has spilled uncommitted pages
// into the WAL file, and the store's own record_run in a tight loop killed at a random moment.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <random>
#include <string>
#include <thread>

#include "campaign/campaign_test_support.hpp"
#include "hilbench/server/campaign/results_store.hpp"

namespace hilbench::server::campaign {
namespace {

using namespace hilbench::server::campaign::testing;

using ResultsStoreCrashTest = TempDirTest;

/// Kills the child once it has written a byte to the pipe (it then waits forever), and checks it
/// died of the signal rather than on its own.
void kill_when_ready(pid_t child, int ready_fd) {
  char byte = 0;
  ASSERT_EQ(::read(ready_fd, &byte, 1), 1) << "the child died before it was ready";
  ASSERT_EQ(byte, 'r') << "the child reported a failure";
  ASSERT_EQ(::kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << status;
}

/// In the child: raw SQL in an open transaction that changes every table, with a page cache
/// so small that SQLite writes uncommitted pages to the WAL file; then waits to be killed.
[[noreturn]] void write_uncommitted_and_wait(const std::string& path, int ready_fd) {
  sqlite3* db = nullptr;
  const auto ok = [&](const char* sql) {
    return sqlite3_exec(db, sql, nullptr, nullptr, nullptr) == SQLITE_OK;
  };
  bool good = sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) == SQLITE_OK &&
              ok("PRAGMA cache_size=10") && ok("BEGIN IMMEDIATE") &&
              ok("UPDATE runs SET status = 'failed', bench_id = 'crashed'") &&
              ok("DELETE FROM checks") && ok("DELETE FROM metrics") &&
              ok("UPDATE campaign SET name = 'half written'");
  sqlite3_stmt* stmt = nullptr;
  good = good && sqlite3_prepare_v2(db,
                                    "INSERT INTO notes (run_id, seq, text) VALUES "
                                    "('hover', ?1, ?2)",
                                    -1, &stmt, nullptr) == SQLITE_OK;
  const std::string filler(500, 'n');
  for (int i = 100; good && i < 4100; ++i) {
    sqlite3_bind_int(stmt, 1, i);
    sqlite3_bind_text(stmt, 2, filler.c_str(), -1, SQLITE_STATIC);
    good = sqlite3_step(stmt) == SQLITE_DONE && sqlite3_reset(stmt) == SQLITE_OK;
  }
  const char byte = good ? 'r' : 'f';
  (void)!::write(ready_fd, &byte, 1);
  for (;;) ::pause();
}

TEST_F(ResultsStoreCrashTest, KilledInsideRawTransactionLeavesCommittedState) {
  const std::string path = this->path("results.sqlite");
  const CampaignResult committed = sample_campaign();
  { ResultsStore::create(path, committed); }  // closed before the fork: no shared connection

  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(pipe_fds[0]);
    write_uncommitted_and_wait(path, pipe_fds[1]);
  }
  ::close(pipe_fds[1]);
  kill_when_ready(child, pipe_fds[0]);
  ::close(pipe_fds[0]);
  // The crash is only a test if uncommitted pages reached the disk.
  ASSERT_TRUE(fs::exists(path + "-wal"));
  EXPECT_GT(fs::file_size(path + "-wal"), 1024u * 1024u);

  ResultsStore store = ResultsStore::open(path);
  expect_same_campaign(committed, store.load());
  RunResult later = committed.runs[0];
  later.notes = {"written after the crash"};
  store.record_run(later);  // the dead writer's lock is gone
  EXPECT_EQ(store.load().runs[0].notes, later.notes);
}

/// Version k of one run: k+1 steps and checks, every value k, so a load shows whether its rows
/// all come from one commit.
RunResult version(int k) {
  RunResult run;
  run.run_id = "looped";
  run.base_run = "looped";
  run.bench_id = "v" + std::to_string(k);
  run.status = k % 2 ? RunStatus::kFailed : RunStatus::kPassed;
  run.parameters = {{"k", std::to_string(k)}};
  for (int i = 0; i <= k % 9; ++i) {
    run.steps.push_back({"s" + std::to_string(i), 1.0 * k, 1.0 * k, {{"m", 1.0 * k}}});
    run.checks.push_back(check("s" + std::to_string(i), "c", 1.0 * k, 1.0 * k, true, "k"));
  }
  // The same note every time: record_run keeps stored notes the new version lacks.
  run.notes = {"looped"};
  return run;
}

TEST_F(ResultsStoreCrashTest, KilledDuringRecordRunLeavesOneWholeVersion) {
  std::mt19937 random(std::random_device{}());
  for (int attempt = 0; attempt < 5; ++attempt) {
    const std::string path = this->path("looped" + std::to_string(attempt) + ".sqlite");
    CampaignResult header = sample_campaign();
    header.runs = {version(0)};
    { ResultsStore::create(path, header); }

    int pipe_fds[2];
    ASSERT_EQ(::pipe(pipe_fds), 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      ::close(pipe_fds[0]);
      try {
        ResultsStore store = ResultsStore::open(path);
        store.record_run(version(1));
        const char byte = 'r';
        (void)!::write(pipe_fds[1], &byte, 1);
        for (int k = 2;; ++k) store.record_run(version(k));
      } catch (...) {
        const char byte = 'f';
        (void)!::write(pipe_fds[1], &byte, 1);
        ::_exit(1);
      }
    }
    ::close(pipe_fds[1]);
    char byte = 0;
    ASSERT_EQ(::read(pipe_fds[0], &byte, 1), 1);
    ASSERT_EQ(byte, 'r');
    std::this_thread::sleep_for(std::chrono::milliseconds(20 + random() % 200));
    ASSERT_EQ(::kill(child, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the writer stopped by itself: " << status;
    ::close(pipe_fds[0]);

    const CampaignResult loaded = ResultsStore::open(path).load();
    ASSERT_EQ(loaded.runs.size(), 1u);
    const std::string& bench = loaded.runs[0].bench_id;
    ASSERT_EQ(bench.rfind('v', 0), 0u) << bench;
    const int k = std::stoi(bench.substr(1));
    EXPECT_GE(k, 1);
    expect_same_run(version(k), loaded.runs[0]);
  }
}

}  // namespace
}  // namespace hilbench::server::campaign
