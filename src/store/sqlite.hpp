#pragma once

// A thin C++ face on SQLite's C API for the run store: prepared statements, transactions and
// errors turned into the exceptions the CLI reports. Private to src/store.

#include <sqlite3.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace evogait::store {

// Throws SQLite's last error on `db`: std::invalid_argument (bad input, exit status 2) for a
// file that cannot be written, a full disk or a file that is not a database; std::runtime_error
// (an internal failure) otherwise.
[[noreturn]] void Throw(const std::string& path, sqlite3* db);
// "check it with sqlite3 PATH 'PRAGMA integrity_check'": how the messages about a damaged file
// end.
std::string IntegrityHint(const std::string& path);

// Runs SQL text without results; throws as Throw.
void Exec(sqlite3* db, const std::string& path, const char* sql);

// A prepared statement; binds by position from 1, steps, reads columns from 0.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& path, const char* sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& Bind(int i, int64_t v);
  Statement& Bind(int i, int v) { return Bind(i, static_cast<int64_t>(v)); }
  Statement& Bind(int i, bool v) { return Bind(i, static_cast<int64_t>(v ? 1 : 0)); }
  Statement& Bind(int i, double v);
  Statement& Bind(int i, const std::string& v);
  Statement& BindNull(int i);
  // True while there is a row.
  bool Step();
  // Steps to the end and resets, keeping the statement for the next bindings.
  void Run();

  int64_t Int(int c) const { return sqlite3_column_int64(stmt_, c); }
  double Real(int c) const { return sqlite3_column_double(stmt_, c); }
  bool IsNull(int c) const { return sqlite3_column_type(stmt_, c) == SQLITE_NULL; }
  std::string Text(int c) const;
  nlohmann::json Json(int c) const;  // null for SQL NULL
  const std::string& path() const { return path_; }

 private:
  void Check(int rc) const;

  sqlite3* db_;
  const std::string& path_;
  sqlite3_stmt* stmt_ = nullptr;
};

// BEGIN IMMEDIATE takes the write lock up front, so that two writers wait for each other (busy
// timeout) instead of failing on a lock upgrade; the destructor rolls back what was not
// committed.
class Transaction {
 public:
  Transaction(sqlite3* db, const std::string& path);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void Commit();

 private:
  sqlite3* db_;
  const std::string& path_;
  bool done_ = false;
};

// The schema of a new database (src/store/schema.sql, compiled in).
extern const char* const kSchema;
// The tags of runs (`runs tag`): a table made when the first tag is given, so that databases
// of evogait versions before it need no new schema version.
inline constexpr const char* kTagsTable =
    "CREATE TABLE IF NOT EXISTS tags (run_id INTEGER NOT NULL REFERENCES runs(id), tag TEXT NOT "
    "NULL, position INTEGER NOT NULL, PRIMARY KEY (run_id, tag))";

// Now in UTC, ISO 8601 ("2026-12-17T18:42:00Z").
std::string Now();

}  // namespace evogait::store
