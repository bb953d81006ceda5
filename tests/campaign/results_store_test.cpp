// ResultsStore (results_store.hpp): a full CampaignResult survives the round trip through
// SQLite (NaN, infinities, a seed above INT64_MAX, notes, a run left running); record_run
// replaces a run's rows without leaving duplicates or moving the run; create refuses an
// existing path; a file that is not a store gives an error naming the path.
#include "hilbench/server/campaign/results_store.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <string>

#include "campaign/campaign_test_support.hpp"

namespace hilbench::server::campaign {
namespace {

using namespace hilbench::server::campaign::testing;

/// Row count of a table for one run, read with libsqlite3 directly rather than through the store.
long long rows_of(const std::string& path, const char* table, const std::string& run_id) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  const std::string sql = std::string("SELECT COUNT(*) FROM ") + table + " WHERE run_id = ?1";
  sqlite3_stmt* stmt = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr), SQLITE_OK) << sql;
  sqlite3_bind_text(stmt, 1, run_id.c_str(), -1, SQLITE_TRANSIENT);
  EXPECT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  const long long n = sqlite3_column_int64(stmt, 0);
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return n;
}

using ResultsStoreTest = TempDirTest;

TEST_F(ResultsStoreTest, FullCampaignRoundTrips) {
  const std::string path = this->path("results.sqlite");
  CampaignResult expected = sample_campaign();
  {
    CampaignResult header = expected;
    header.runs.clear();
    ResultsStore store = ResultsStore::create(path, header);
    for (const RunResult& run : expected.runs) {
      store.mark_running(run);
      store.record_run(run);
    }
    // A run the runner started and never finished (it was killed): it stays kRunning.
    RunResult interrupted;
    interrupted.run_id = "monte_carlo/3";
    interrupted.base_run = "monte_carlo";
    interrupted.sweep_index = 3;
    interrupted.seed = 12345;
    interrupted.parameters = {{"mass_kg", "2.1"}};
    interrupted.bench_id = "b3";
    interrupted.run_folder = "monte_carlo_3";
    interrupted.started_unix_s = 1735690000.5;
    store.mark_running(interrupted);
    store.add_note("monte_carlo/3", "bench b3 stopped answering");
    interrupted.status = RunStatus::kRunning;
    interrupted.notes = {"bench b3 stopped answering"};
    expected.runs.push_back(interrupted);
    store.add_note("hover", "second note");
    expected.runs[1].notes.push_back("second note");
  }
  const CampaignResult loaded = ResultsStore::open(path).load();
  expect_same_campaign(expected, loaded);
  ASSERT_EQ(loaded.runs.size(), 4u);
  EXPECT_EQ(loaded.runs[3].status, RunStatus::kRunning);
  EXPECT_TRUE(std::isnan(loaded.runs[1].checks[1].value));
  EXPECT_TRUE(std::isnan(loaded.runs[1].steps[0].metrics.at("nan_metric")));
  EXPECT_FALSE(loaded.all_passed());
}

TEST_F(ResultsStoreTest, HeaderRunsAreRecordedAtCreation) {
  const std::string path = this->path("results.sqlite");
  CampaignResult plan = sample_campaign();
  for (RunResult& run : plan.runs) {
    run.status = RunStatus::kPending;
    run.steps.clear();
    run.checks.clear();
  }
  ResultsStore::create(path, plan);
  expect_same_campaign(plan, ResultsStore::open(path).load());
}

TEST_F(ResultsStoreTest, RecordRunReplacesRowsAndKeepsTheRunsPlace) {
  const std::string path = this->path("results.sqlite");
  CampaignResult c = sample_campaign();
  CampaignResult header = c;
  header.runs.clear();
  ResultsStore store = ResultsStore::create(path, header);
  for (const RunResult& run : c.runs) store.record_run(run);

  RunResult again = c.runs[0];  // "sweep/0": 2 steps, 3 metrics, 2 checks, 2 parameters
  again.status = RunStatus::kFailed;
  again.parameters = {{"gain.pitch", "2.0"}};
  again.steps.resize(1);
  again.steps[0].metrics = {{"rms_deg", 0.5}};
  again.checks = {check("takeoff", "rms", 0.5, 0.1, false, "0.5 > 0.1")};
  store.record_run(again);
  store.record_run(again);  // twice: still one set of rows

  EXPECT_EQ(rows_of(path, "runs", "sweep/0"), 1);
  EXPECT_EQ(rows_of(path, "parameters", "sweep/0"), 1);
  EXPECT_EQ(rows_of(path, "steps", "sweep/0"), 1);
  EXPECT_EQ(rows_of(path, "metrics", "sweep/0"), 1);
  EXPECT_EQ(rows_of(path, "checks", "sweep/0"), 1);
  EXPECT_EQ(rows_of(path, "notes", "sweep/0"), 0);
  const CampaignResult loaded = store.load();
  ASSERT_EQ(loaded.runs.size(), 3u);
  expect_same_run(again, loaded.runs[0]);  // first written, still first
  expect_same_run(c.runs[1], loaded.runs[1]);
  expect_same_run(c.runs[2], loaded.runs[2]);
}

TEST_F(ResultsStoreTest, MarkRunningClearsAnEarlierAttempt) {
  const std::string path = this->path("results.sqlite");
  CampaignResult c = sample_campaign();
  ResultsStore store = ResultsStore::create(path, c);  // recorded as passed
  RunResult requeued = c.runs[0];
  requeued.bench_id = "b9";
  store.mark_running(requeued);
  const RunResult loaded = store.load().runs[0];
  EXPECT_EQ(loaded.status, RunStatus::kRunning);
  EXPECT_EQ(loaded.bench_id, "b9");
  EXPECT_EQ(loaded.parameters, c.runs[0].parameters);
  EXPECT_TRUE(loaded.steps.empty());
  EXPECT_TRUE(loaded.checks.empty());
}

TEST_F(ResultsStoreTest, NotesAreNeverLostNorDoubled) {
  const std::string path = this->path("results.sqlite");
  CampaignResult c = sample_campaign();
  c.runs.resize(1);
  RunResult run = c.runs[0];
  c.runs.clear();
  ResultsStore store = ResultsStore::create(path, c);
  store.mark_running(run);
  store.add_note(run.run_id, "re-queued");
  run.notes = {"final"};
  store.record_run(run);
  EXPECT_EQ(store.load().runs[0].notes, (std::vector<std::string>{"re-queued", "final"}));
  run.notes = {"re-queued", "final"};
  store.record_run(run);
  EXPECT_EQ(store.load().runs[0].notes, (std::vector<std::string>{"re-queued", "final"}));
  const std::string error = error_of([&] { store.add_note("nope", "x"); });
  EXPECT_TRUE(contains(error, "'nope'")) << error;
  EXPECT_TRUE(contains(error, path)) << error;
}

TEST_F(ResultsStoreTest, CreateRefusesAnExistingStoreAndFile) {
  const std::string path = this->path("results.sqlite");
  const CampaignResult c = sample_campaign();
  ResultsStore::create(path, c);
  CampaignResult other = c;
  other.campaign = "other";
  std::string error = error_of([&] { ResultsStore::create(path, other); });
  EXPECT_TRUE(contains(error, path)) << error;
  EXPECT_TRUE(contains(error, "already exists")) << error;
  expect_same_campaign(c, ResultsStore::open(path).load());  // untouched

  const std::string text_file = this->path("notes.txt");
  write_file(text_file, "keep me\n");
  error = error_of([&] { ResultsStore::create(text_file, c); });
  EXPECT_TRUE(contains(error, text_file)) << error;
  EXPECT_EQ(read_file(text_file), "keep me\n");

  ResultsStore::create(path, other, ResultsStore::IfExists::kReplace);
  const CampaignResult replaced = ResultsStore::open(path).load();
  EXPECT_EQ(replaced.campaign, "other");
  EXPECT_EQ(replaced.runs.size(), c.runs.size());
}

TEST_F(ResultsStoreTest, StoreIsInWalModeWithItsSchemaVersion) {
  const std::string path = this->path("results.sqlite");
  ResultsStore::create(path, sample_campaign());
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &stmt, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0)), "wal");
  sqlite3_finalize(stmt);
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT schema_version FROM campaign", -1, &stmt, nullptr),
            SQLITE_OK);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(stmt, 0), kResultsSchemaVersion);
  sqlite3_finalize(stmt);
  sqlite3_close(db);
}

TEST_F(ResultsStoreTest, NotAStoreGivesAnErrorNamingThePath) {
  const std::string text = this->path("campaign.yaml");
  write_file(text, std::string(4096, 'x'));
  std::string error = error_of([&] { ResultsStore::open(text).load(); });
  EXPECT_TRUE(contains(error, text)) << error;
  EXPECT_TRUE(contains(error, "not a database")) << error;

  // A real store whose header was overwritten.
  const std::string corrupt = this->path("corrupt.sqlite");
  ResultsStore::create(corrupt, sample_campaign());
  std::string bytes = read_file(corrupt);
  ASSERT_GT(bytes.size(), 100u);
  bytes.replace(0, 100, std::string(100, '\x5a'));
  write_file(corrupt, bytes);
  for (const char* suffix : {"-wal", "-shm"}) fs::remove(corrupt + suffix);
  error = error_of([&] { ResultsStore::open(corrupt).load(); });
  EXPECT_TRUE(contains(error, corrupt)) << error;

  // An SQLite database of something else.
  const std::string foreign = this->path("foreign.sqlite");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(foreign.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE t (x)", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  error = error_of([&] { ResultsStore::open(foreign); });
  EXPECT_TRUE(contains(error, foreign)) << error;
  EXPECT_TRUE(contains(error, "campaign")) << error;

  const std::string missing = this->path("missing.sqlite");
  error = error_of([&] { ResultsStore::open(missing); });
  EXPECT_TRUE(contains(error, missing)) << error;
  EXPECT_FALSE(fs::exists(missing));
}

TEST(RunStatusName, NamesEveryStatus) {
  EXPECT_STREQ(run_status_name(RunStatus::kPending), "pending");
  EXPECT_STREQ(run_status_name(RunStatus::kRunning), "running");
  EXPECT_STREQ(run_status_name(RunStatus::kPassed), "passed");
  EXPECT_STREQ(run_status_name(RunStatus::kFailed), "failed");
  EXPECT_STREQ(run_status_name(RunStatus::kError), "error");
}

TEST(CampaignResultAllPassed, OnlyWhenEveryRunPassed) {
  CampaignResult c = sample_campaign();
  EXPECT_FALSE(c.all_passed());
  for (RunResult& run : c.runs) run.status = RunStatus::kPassed;
  EXPECT_TRUE(c.all_passed());
  c.runs.back().status = RunStatus::kRunning;
  EXPECT_FALSE(c.all_passed());
  c.runs.clear();
  EXPECT_FALSE(c.all_passed());
}

}  // namespace
}  // namespace hilbench::server::campaign
