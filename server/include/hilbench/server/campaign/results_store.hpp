#pragma once
// The results of one campaign in one SQLite file, written by the runner as runs start and end
// and read back by `hilbench campaign report` (and anything else that speaks SQL).
//
// Tables (schema version kSchemaVersion):
//   campaign   (name, file, sha256, started_utc, schema_version)         one row
//   runs       (id, run_id UNIQUE, base_run, sweep_index, seed, bench_id, mode, run_folder,
//               status, error, started_unix_s, duration_wall_s)          id: insertion order
//   parameters (run_id, key, value)
//   steps      (run_id, step_index, name, start_s, end_s)
//   metrics    (run_id, step_index, name, value)
//   checks     (run_id, seq, step, name, metric, value, "limit", comparison, passed, message)
//   notes      (run_id, seq, text)
// seed is decimal TEXT (SQLite's INTEGER is signed 64-bit); status is run_status_name();
// a NaN REAL is stored as NULL and loads as NaN.
//
// Crash safety: journal_mode=WAL and synchronous=FULL, and every write is one BEGIN IMMEDIATE
// ... COMMIT transaction (rolled back on any error), so a runner killed at any moment, kill -9
// included, leaves the store as of its last committed write: a run's rows are all old or all
// new, never mixed. A run that was marked running and never recorded loads as kRunning, which a
// reader reports as interrupted. One writer at a time; readers may read while it writes.
//
// Errors are std::runtime_error naming the store's path and SQLite's message.
#include <memory>
#include <string>

#include "hilbench/server/campaign/campaign_results.hpp"

namespace hilbench::server::campaign {

namespace sqlite {
class Database;
}

inline constexpr int kResultsSchemaVersion = 1;

class ResultsStore {
 public:
  enum class IfExists {
    kRefuse,   ///< an existing path is an error (a campaign's results are never overwritten
               ///< by accident)
    kReplace,  ///< the old store (and its -wal/-shm files) is deleted first
  };

  /// Creates the store at path with the campaign's name, file, sha256 and start time from
  /// header; header.runs, if any, are recorded too (e.g. the plan, as kPending), all in one
  /// transaction. Throws when path exists and if_exists is kRefuse.
  static ResultsStore create(const std::string& path, const CampaignResult& header,
                             IfExists if_exists = IfExists::kRefuse);
  /// Opens an existing store (read and write where the file allows). Throws when path does not
  /// exist, is not an SQLite database, or is not a results store of a known schema version.
  static ResultsStore open(const std::string& path);

  ResultsStore(ResultsStore&&) noexcept;
  ResultsStore& operator=(ResultsStore&&) noexcept;
  ~ResultsStore();

  /// Inserts or updates the run as kRunning with its identity, bench, mode, folder, start time
  /// and parameters; its steps, metrics and checks from an earlier attempt are removed (a
  /// re-queued run starts again). Notes are merged as in record_run.
  void mark_running(const RunResult& run);
  /// Writes the run as given, replacing every row it had (run, parameters, steps, metrics,
  /// checks) in one transaction; a new run_id is appended after the others. Notes: run.notes,
  /// preceded by any note stored earlier (add_note) that run.notes does not hold, so a note is
  /// never lost and never doubled.
  void record_run(const RunResult& run);
  /// Appends a note to a stored run; throws when run_id is not in the store.
  void add_note(const std::string& run_id, const std::string& text);

  /// The whole campaign; runs in the order they were first written.
  CampaignResult load() const;
  const std::string& path() const;

 private:
  explicit ResultsStore(std::unique_ptr<sqlite::Database> db);
  void write_run(const RunResult& run, bool running);

  std::unique_ptr<sqlite::Database> db_;
};

}  // namespace hilbench::server::campaign
