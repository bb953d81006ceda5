#pragma once
// A thin RAII layer over libsqlite3 for the results store: a connection, prepared statements
// with bound parameters (SQL text is never assembled from values), and a BEGIN IMMEDIATE
// transaction that rolls back unless committed. Every error is a std::runtime_error that names
// the database path and SQLite's message. Private to server/src/campaign.
#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace hilbench::server::campaign::sqlite {

class Database {
 public:
  /// flags as for sqlite3_open_v2 (SQLITE_OPEN_READWRITE, ...).
  Database(std::string path, int flags);
  ~Database();
  Database(Database&& other) noexcept;
  Database& operator=(Database&& other) noexcept;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  /// Runs SQL without parameters (schema, pragmas); `what` says what it was for in errors.
  void exec(const char* sql, std::string_view what);
  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }
  /// Throws "results store PATH: WHAT: <sqlite message>".
  [[noreturn]] void fail(std::string_view what) const;

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(const Database& db, const char* sql, std::string_view what);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters are 1-based, as in SQLite.
  Statement& bind(int index, std::string_view text);
  Statement& bind(int index, std::int64_t value);
  /// NaN is stored as NULL (SQLite turns a NaN REAL into NULL anyway; this makes it explicit).
  Statement& bind(int index, double value);
  /// Steps once: true while there is a row to read.
  bool step();
  /// Steps to completion of a statement that returns no rows, then resets it for reuse.
  void run();
  void reset();

  std::string text(int column) const;
  std::int64_t integer(int column) const;
  /// NULL reads as NaN.
  double real(int column) const;
  bool is_null(int column) const;

 private:
  const Database* db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string what_;
};

/// kWrite: BEGIN IMMEDIATE at construction (the write lock is taken up front, so a second
/// writer waits for busy_timeout rather than failing half way). kRead: BEGIN (deferred), so
/// that every SELECT inside reads the same commit. ROLLBACK on destruction unless committed.
class Transaction {
 public:
  enum class Kind { kWrite, kRead };
  explicit Transaction(Database& db, Kind kind = Kind::kWrite);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Database& db_;
  bool open_ = true;
};

}  // namespace hilbench::server::campaign::sqlite
