#include "hilbench/server/campaign/results_store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "sqlite_db.hpp"

namespace hilbench::server::campaign {
namespace {

using sqlite::Database;
using sqlite::Statement;
using sqlite::Transaction;

constexpr const char* kSchema = R"sql(
CREATE TABLE campaign (
  name TEXT NOT NULL,
  file TEXT NOT NULL,
  sha256 TEXT NOT NULL,
  started_utc TEXT NOT NULL,
  schema_version INTEGER NOT NULL
);
CREATE TABLE runs (
  id INTEGER PRIMARY KEY,
  run_id TEXT NOT NULL UNIQUE,
  base_run TEXT NOT NULL,
  sweep_index INTEGER NOT NULL,
  seed TEXT NOT NULL,
  bench_id TEXT NOT NULL,
  mode TEXT NOT NULL,
  run_folder TEXT NOT NULL,
  status TEXT NOT NULL,
  error TEXT NOT NULL,
  started_unix_s REAL,
  duration_wall_s REAL
);
CREATE TABLE parameters (
  run_id TEXT NOT NULL REFERENCES runs(run_id),
  key TEXT NOT NULL,
  value TEXT NOT NULL,
  PRIMARY KEY (run_id, key)
);
CREATE TABLE steps (
  run_id TEXT NOT NULL REFERENCES runs(run_id),
  step_index INTEGER NOT NULL,
  name TEXT NOT NULL,
  start_s REAL,
  end_s REAL,
  PRIMARY KEY (run_id, step_index)
);
CREATE TABLE metrics (
  run_id TEXT NOT NULL REFERENCES runs(run_id),
  step_index INTEGER NOT NULL,
  name TEXT NOT NULL,
  value REAL,
  PRIMARY KEY (run_id, step_index, name)
);
CREATE TABLE checks (
  run_id TEXT NOT NULL REFERENCES runs(run_id),
  seq INTEGER NOT NULL,
  step TEXT NOT NULL,
  name TEXT NOT NULL,
  metric TEXT NOT NULL,
  value REAL,
  "limit" REAL,
  comparison TEXT NOT NULL,
  passed INTEGER NOT NULL,
  message TEXT NOT NULL,
  PRIMARY KEY (run_id, seq)
);
CREATE TABLE notes (
  run_id TEXT NOT NULL REFERENCES runs(run_id),
  seq INTEGER NOT NULL,
  text TEXT NOT NULL,
  PRIMARY KEY (run_id, seq)
);
)sql";

/// Per-connection settings. synchronous=FULL: a COMMIT that returned is on the disk, which
/// WAL's default (NORMAL) does not promise after a power cut.
void configure_connection(Database& db) {
  if (sqlite3_busy_timeout(db.handle(), 10000) != SQLITE_OK) db.fail("set busy timeout");
  db.exec("PRAGMA synchronous=FULL", "set synchronous=FULL");
  db.exec("PRAGMA foreign_keys=ON", "enable foreign keys");
}

void set_wal(Database& db) {
  Statement pragma(db, "PRAGMA journal_mode=WAL", "set journal_mode=WAL");
  if (!pragma.step() || pragma.text(0) != "wal") {
    throw std::runtime_error("results store " + db.path() +
                             ": the file system does not allow journal_mode=WAL");
  }
}

std::optional<RunStatus> parse_status(const std::string& name) {
  for (RunStatus s : {RunStatus::kPending, RunStatus::kRunning, RunStatus::kPassed,
                      RunStatus::kFailed, RunStatus::kError}) {
    if (name == run_status_name(s)) return s;
  }
  return std::nullopt;
}

std::uint64_t parse_seed(const Database& db, const std::string& run_id, const std::string& text) {
  std::uint64_t seed = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), seed);
  if (ec != std::errc() || end != text.data() + text.size()) {
    throw std::runtime_error("results store " + db.path() + ": run '" + run_id +
                             "': seed is not an unsigned integer: '" + text + "'");
  }
  return seed;
}

std::vector<std::string> stored_notes(const Database& db, const std::string& run_id) {
  Statement select(db, "SELECT text FROM notes WHERE run_id = ?1 ORDER BY seq", "read notes");
  select.bind(1, run_id);
  std::vector<std::string> notes;
  while (select.step()) notes.push_back(select.text(0));
  return notes;
}

/// Stored notes that `given` does not hold (as a multiset), then `given`.
std::vector<std::string> merge_notes(const std::vector<std::string>& stored,
                                     const std::vector<std::string>& given) {
  std::map<std::string, int> unmatched;
  for (const std::string& n : given) ++unmatched[n];
  std::vector<std::string> merged;
  for (const std::string& n : stored) {
    auto it = unmatched.find(n);
    if (it != unmatched.end() && it->second > 0) {
      --it->second;
    } else {
      merged.push_back(n);
    }
  }
  merged.insert(merged.end(), given.begin(), given.end());
  return merged;
}

void delete_rows_of(Database& db, const std::string& run_id, bool with_notes) {
  for (const char* sql :
       {"DELETE FROM parameters WHERE run_id = ?1", "DELETE FROM metrics WHERE run_id = ?1",
        "DELETE FROM steps WHERE run_id = ?1", "DELETE FROM checks WHERE run_id = ?1"}) {
    Statement(db, sql, "delete a run's rows").bind(1, run_id).run();
  }
  if (with_notes) {
    Statement(db, "DELETE FROM notes WHERE run_id = ?1", "delete a run's notes")
        .bind(1, run_id)
        .run();
  }
}

void upsert_run_row(Database& db, const RunResult& run, RunStatus status) {
  // ON CONFLICT ... DO UPDATE keeps the row's id, so a run keeps its place in the order.
  Statement upsert(db, R"sql(
    INSERT INTO runs (run_id, base_run, sweep_index, seed, bench_id, mode, run_folder, status,
                      error, started_unix_s, duration_wall_s)
    VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)
    ON CONFLICT (run_id) DO UPDATE SET
      base_run = excluded.base_run, sweep_index = excluded.sweep_index, seed = excluded.seed,
      bench_id = excluded.bench_id, mode = excluded.mode, run_folder = excluded.run_folder,
      status = excluded.status, error = excluded.error,
      started_unix_s = excluded.started_unix_s, duration_wall_s = excluded.duration_wall_s
  )sql",
                   "write run");
  upsert.bind(1, run.run_id)
      .bind(2, run.base_run)
      .bind(3, static_cast<std::int64_t>(run.sweep_index))
      .bind(4, std::to_string(run.seed))
      .bind(5, run.bench_id)
      .bind(6, run.mode)
      .bind(7, run.run_folder)
      .bind(8, std::string_view(run_status_name(status)))
      .bind(9, run.error)
      .bind(10, run.started_unix_s)
      .bind(11, run.duration_wall_s)
      .run();
}

void insert_parameters(Database& db, const RunResult& run) {
  Statement insert(db, "INSERT INTO parameters (run_id, key, value) VALUES (?1, ?2, ?3)",
                   "write parameter");
  for (const auto& [key, value] : run.parameters)
    insert.bind(1, run.run_id).bind(2, key).bind(3, value).run();
}

void insert_steps_and_checks(Database& db, const RunResult& run) {
  Statement step(db,
                 "INSERT INTO steps (run_id, step_index, name, start_s, end_s) "
                 "VALUES (?1, ?2, ?3, ?4, ?5)",
                 "write step");
  Statement metric(db,
                   "INSERT INTO metrics (run_id, step_index, name, value) VALUES (?1, ?2, ?3, ?4)",
                   "write metric");
  for (std::size_t i = 0; i < run.steps.size(); ++i) {
    const StepResult& s = run.steps[i];
    const auto index = static_cast<std::int64_t>(i);
    step.bind(1, run.run_id).bind(2, index).bind(3, s.name).bind(4, s.start_s).bind(5, s.end_s);
    step.run();
    for (const auto& [name, value] : s.metrics) {
      metric.bind(1, run.run_id).bind(2, index).bind(3, name).bind(4, value).run();
    }
  }
  Statement check(db, R"sql(
    INSERT INTO checks (run_id, seq, step, name, metric, value, "limit", comparison, passed,
                        message)
    VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)
  )sql",
                  "write check");
  for (std::size_t i = 0; i < run.checks.size(); ++i) {
    const CheckVerdict& c = run.checks[i];
    check.bind(1, run.run_id)
        .bind(2, static_cast<std::int64_t>(i))
        .bind(3, c.step)
        .bind(4, c.name)
        .bind(5, c.metric)
        .bind(6, c.value)
        .bind(7, c.limit)
        .bind(8, c.comparison)
        .bind(9, std::int64_t{c.passed ? 1 : 0})
        .bind(10, c.message)
        .run();
  }
}

void insert_notes(Database& db, const std::string& run_id, const std::vector<std::string>& notes,
                  std::int64_t first_seq) {
  Statement insert(db, "INSERT INTO notes (run_id, seq, text) VALUES (?1, ?2, ?3)", "write note");
  for (std::size_t i = 0; i < notes.size(); ++i) {
    insert.bind(1, run_id).bind(2, first_seq + static_cast<std::int64_t>(i)).bind(3, notes[i]);
    insert.run();
  }
}

void require_run_id(const Database& db, const RunResult& run) {
  if (run.run_id.empty()) {
    throw std::runtime_error("results store " + db.path() + ": a run without a run_id");
  }
}

}  // namespace

ResultsStore::ResultsStore(std::unique_ptr<sqlite::Database> db) : db_(std::move(db)) {}
ResultsStore::ResultsStore(ResultsStore&&) noexcept = default;
ResultsStore& ResultsStore::operator=(ResultsStore&&) noexcept = default;
ResultsStore::~ResultsStore() = default;

const std::string& ResultsStore::path() const { return db_->path(); }

ResultsStore ResultsStore::create(const std::string& path, const CampaignResult& header,
                                  IfExists if_exists) {
  if (if_exists == IfExists::kReplace) {
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
      std::error_code ignored;
      std::filesystem::remove(path + suffix, ignored);
    }
  }
  // O_EXCL: the check for an existing store and the creation are one step, so two runners
  // started on the same path cannot both believe they own it.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (errno == EEXIST) {
      throw std::runtime_error("results store " + path +
                               " already exists; not overwriting it (choose another --out or "
                               "remove it)");
    }
    throw std::runtime_error("results store " + path + ": cannot create: " + std::strerror(errno));
  }
  ::close(fd);
  try {
    auto db = std::make_unique<Database>(path, SQLITE_OPEN_READWRITE);
    set_wal(*db);
    configure_connection(*db);
    ResultsStore store(std::move(db));
    Transaction transaction(*store.db_);
    store.db_->exec(kSchema, "create tables");
    Statement insert(*store.db_,
                     "INSERT INTO campaign (name, file, sha256, started_utc, schema_version) "
                     "VALUES (?1, ?2, ?3, ?4, ?5)",
                     "write campaign");
    insert.bind(1, header.campaign)
        .bind(2, header.file)
        .bind(3, header.file_sha256)
        .bind(4, header.started_utc)
        .bind(5, std::int64_t{kResultsSchemaVersion})
        .run();
    for (const RunResult& run : header.runs) store.write_run(run, false);
    transaction.commit();
    return store;
  } catch (...) {
    // A store without its schema would only be refused later: take it away again.
    for (const char* suffix : {"", "-wal", "-shm"}) {
      std::error_code ignored;
      std::filesystem::remove(path + suffix, ignored);
    }
    throw;
  }
}

ResultsStore ResultsStore::open(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::runtime_error("results store " + path + ": not found (or not a regular file)");
  }
  auto db = std::make_unique<Database>(path, SQLITE_OPEN_READWRITE);
  configure_connection(*db);
  Statement version(*db, "SELECT schema_version FROM campaign",
                    "read the campaign table of a hilbench results store");
  if (!version.step()) {
    throw std::runtime_error("results store " + path + ": the campaign table is empty");
  }
  const std::int64_t found = version.integer(0);
  if (found != kResultsSchemaVersion) {
    throw std::runtime_error("results store " + path + ": schema version " + std::to_string(found) +
                             ", this hilbench reads version " +
                             std::to_string(kResultsSchemaVersion));
  }
  return ResultsStore(std::move(db));
}

void ResultsStore::write_run(const RunResult& run, bool running) {
  Database& db = *db_;
  require_run_id(db, run);
  const std::vector<std::string> notes = merge_notes(stored_notes(db, run.run_id), run.notes);
  upsert_run_row(db, run, running ? RunStatus::kRunning : run.status);
  delete_rows_of(db, run.run_id, true);
  insert_parameters(db, run);
  if (!running) insert_steps_and_checks(db, run);
  insert_notes(db, run.run_id, notes, 0);
}

void ResultsStore::mark_running(const RunResult& run) {
  Transaction transaction(*db_);
  write_run(run, true);
  transaction.commit();
}

void ResultsStore::record_run(const RunResult& run) {
  Transaction transaction(*db_);
  write_run(run, false);
  transaction.commit();
}

void ResultsStore::add_note(const std::string& run_id, const std::string& text) {
  Database& db = *db_;
  Transaction transaction(db);
  Statement exists(db, "SELECT 1 FROM runs WHERE run_id = ?1", "find run");
  exists.bind(1, run_id);
  if (!exists.step()) {
    throw std::runtime_error("results store " + db.path() + ": add_note: no run '" + run_id + "'");
  }
  Statement next(db, "SELECT COALESCE(MAX(seq) + 1, 0) FROM notes WHERE run_id = ?1",
                 "number note");
  next.bind(1, run_id);
  next.step();
  insert_notes(db, run_id, {text}, next.integer(0));
  transaction.commit();
}

CampaignResult ResultsStore::load() const {
  Database& db = *db_;
  Transaction snapshot(db, Transaction::Kind::kRead);
  CampaignResult result;
  {
    Statement campaign(db, "SELECT name, file, sha256, started_utc FROM campaign",
                       "read the campaign table");
    if (!campaign.step()) {
      throw std::runtime_error("results store " + db.path() + ": the campaign table is empty");
    }
    result.campaign = campaign.text(0);
    result.file = campaign.text(1);
    result.file_sha256 = campaign.text(2);
    result.started_utc = campaign.text(3);
  }
  std::map<std::string, std::size_t> index_of;  // run_id -> index in result.runs
  {
    Statement runs(db, R"sql(
      SELECT run_id, base_run, sweep_index, seed, bench_id, mode, run_folder, status, error,
             started_unix_s, duration_wall_s
      FROM runs ORDER BY id
    )sql",
                   "read runs");
    while (runs.step()) {
      RunResult run;
      run.run_id = runs.text(0);
      run.base_run = runs.text(1);
      run.sweep_index = static_cast<int>(runs.integer(2));
      run.seed = parse_seed(db, run.run_id, runs.text(3));
      run.bench_id = runs.text(4);
      run.mode = runs.text(5);
      run.run_folder = runs.text(6);
      const std::string status = runs.text(7);
      const std::optional<RunStatus> parsed = parse_status(status);
      if (!parsed) {
        throw std::runtime_error("results store " + db.path() + ": run '" + run.run_id +
                                 "': unknown status '" + status + "'");
      }
      run.status = *parsed;
      run.error = runs.text(8);
      run.started_unix_s = runs.real(9);
      run.duration_wall_s = runs.real(10);
      index_of[run.run_id] = result.runs.size();
      result.runs.push_back(std::move(run));
    }
  }
  // Foreign keys keep child rows from naming a missing run; one that does was edited by hand.
  const auto run_of = [&](const std::string& run_id) -> RunResult& {
    const auto it = index_of.find(run_id);
    if (it == index_of.end()) {
      throw std::runtime_error("results store " + db.path() + ": rows for unknown run '" + run_id +
                               "'");
    }
    return result.runs[it->second];
  };
  {
    Statement parameters(db, "SELECT run_id, key, value FROM parameters", "read parameters");
    while (parameters.step()) {
      run_of(parameters.text(0)).parameters[parameters.text(1)] = parameters.text(2);
    }
  }
  {
    Statement steps(db,
                    "SELECT run_id, step_index, name, start_s, end_s FROM steps "
                    "ORDER BY run_id, step_index",
                    "read steps");
    while (steps.step()) {
      RunResult& run = run_of(steps.text(0));
      if (steps.integer(1) != static_cast<std::int64_t>(run.steps.size())) {
        throw std::runtime_error("results store " + db.path() + ": run '" + run.run_id +
                                 "': step indices are not 0, 1, 2, ...");
      }
      StepResult step;
      step.name = steps.text(2);
      step.start_s = steps.real(3);
      step.end_s = steps.real(4);
      run.steps.push_back(std::move(step));
    }
  }
  {
    Statement metrics(db, "SELECT run_id, step_index, name, value FROM metrics", "read metrics");
    while (metrics.step()) {
      RunResult& run = run_of(metrics.text(0));
      const std::int64_t step = metrics.integer(1);
      if (step < 0 || step >= static_cast<std::int64_t>(run.steps.size())) {
        throw std::runtime_error("results store " + db.path() + ": run '" + run.run_id +
                                 "': a metric of step " + std::to_string(step) +
                                 ", which does not exist");
      }
      run.steps[static_cast<std::size_t>(step)].metrics[metrics.text(2)] = metrics.real(3);
    }
  }
  {
    Statement checks(db, R"sql(
      SELECT run_id, step, name, metric, value, "limit", comparison, passed, message
      FROM checks ORDER BY run_id, seq
    )sql",
                     "read checks");
    while (checks.step()) {
      CheckVerdict check;
      check.step = checks.text(1);
      check.name = checks.text(2);
      check.metric = checks.text(3);
      check.value = checks.real(4);
      check.limit = checks.real(5);
      check.comparison = checks.text(6);
      check.passed = checks.integer(7) != 0;
      check.message = checks.text(8);
      run_of(checks.text(0)).checks.push_back(std::move(check));
    }
  }
  {
    Statement notes(db, "SELECT run_id, text FROM notes ORDER BY run_id, seq", "read notes");
    while (notes.step()) run_of(notes.text(0)).notes.push_back(notes.text(1));
  }
  snapshot.commit();
  return result;
}

}  // namespace hilbench::server::campaign
