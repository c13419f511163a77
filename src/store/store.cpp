// The run database: opening (or creating) it, sweeps, run ids. Records are written in
// write.cpp and read in read.cpp.
#include "evogait/store/store.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "evogait/core/version.hpp"
#include "sqlite.hpp"

namespace evogait {
namespace {

using store::Exec;
using store::Statement;
using store::Transaction;

constexpr const char* kApplication = "evogait";
constexpr int kBusyTimeoutMs = 60000;

int64_t Count(sqlite3* db, const std::string& path, const char* sql) {
  Statement q(db, path, sql);
  q.Step();
  return q.Int(0);
}

}  // namespace

RunStore::RunStore(const std::string& path, Mode mode) : path_(path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool exists = fs::exists(path, ec);
  if (exists && !fs::is_regular_file(path, ec)) {
    throw std::invalid_argument(fmt::format("{}: not an evogait database (not a file)", path));
  }
  if (!exists && mode != Mode::kCreate) {
    throw std::invalid_argument(
        fmt::format("{}: no such run database (evogait learn records runs into it)", path));
  }
  const fs::path parent = fs::path(path).has_parent_path() ? fs::path(path).parent_path() : ".";
  if (!exists && !fs::is_directory(parent, ec)) {
    throw std::invalid_argument(
        fmt::format("{}: cannot create the run database: no folder '{}'", path, parent.string()));
  }
  const bool writable = mode != Mode::kReadOnly && (exists ? access(path.c_str(), W_OK) == 0
                                                           : access(parent.c_str(), W_OK) == 0);
  if (!writable && mode == Mode::kCreate) {
    throw std::invalid_argument(fmt::format("{}: cannot write the run database (read-only)", path));
  }
  const int flags = (writable ? SQLITE_OPEN_READWRITE : SQLITE_OPEN_READONLY) |
                    (mode == Mode::kCreate ? SQLITE_OPEN_CREATE : 0) | SQLITE_OPEN_NOMUTEX;
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::invalid_argument(fmt::format("{}: cannot open the run database ({})", path, msg));
  }
  try {
    sqlite3_busy_timeout(db_, kBusyTimeoutMs);
    // Read before writing anything: a file that is not ours is left exactly as it was.
    if (Count(db_, path_, "SELECT count(*) FROM sqlite_master") == 0) {
      if (!writable) throw std::invalid_argument(fmt::format("{}: not an evogait database", path));
      Transaction t(db_, path_);
      // Another process may have created it meanwhile.
      if (Count(db_, path_, "SELECT count(*) FROM sqlite_master") == 0) {
        Exec(db_, path_, store::kSchema);
        Statement m(db_, path_, "INSERT INTO meta (key, value) VALUES (?, ?)");
        m.Bind(1, std::string("application")).Bind(2, std::string(kApplication)).Run();
        m.Bind(1, std::string("schema_version")).Bind(2, std::to_string(kStoreSchemaVersion)).Run();
        m.Bind(1, std::string("created_by")).Bind(2, std::string(kVersion)).Run();
      }
      t.Commit();
    }
    std::string application, version;
    if (Count(db_, path_,
              "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'meta'") == 1) {
      Statement q(db_, path_, "SELECT key, value FROM meta");
      while (q.Step()) {
        if (q.Text(0) == "application") application = q.Text(1);
        if (q.Text(0) == "schema_version") version = q.Text(1);
      }
    }
    if (application != kApplication) {
      throw std::invalid_argument(fmt::format("{}: not an evogait database", path));
    }
    const int schema = std::atoi(version.c_str());
    if (schema > kStoreSchemaVersion) {
      throw std::invalid_argument(
          fmt::format("{}: schema version {} is newer than this evogait's ({}); use a newer "
                      "evogait",
                      path, schema, kStoreSchemaVersion));
    }
    // Every table, before anything is written: a damaged file is refused whole instead of
    // half-way through a new run.
    std::vector<std::string> tables;
    {
      Statement q(db_, path_, "SELECT name FROM sqlite_master WHERE type = 'table'");
      while (q.Step()) tables.push_back(q.Text(0));
    }
    for (const char* table : {"meta", "sweeps", "runs", "generations", "individuals",
                              "optimizer_stats", "checkpoints"}) {
      if (std::find(tables.begin(), tables.end(), table) == tables.end()) {
        throw std::invalid_argument(
            fmt::format("{}: the run database lacks its table '{}' (damaged); {}", path, table,
                        store::IntegrityHint(path)));
      }
    }
    if (writable) {
      // Switching a fresh file to WAL takes an exclusive lock, and SQLite answers SQLITE_BUSY
      // at once (no busy handler) while another process reads it: retry within the timeout.
      // Once in WAL (it persists in the file) the pragma changes nothing.
      for (int waited_ms = 0;; waited_ms += 10) {
        const int rc = sqlite3_exec(db_, "PRAGMA journal_mode = WAL", nullptr, nullptr, nullptr);
        if (rc == SQLITE_OK) break;
        if ((rc != SQLITE_BUSY && rc != SQLITE_LOCKED) || waited_ms >= kBusyTimeoutMs) {
          Exec(db_, path_, "PRAGMA journal_mode = WAL");  // throws, naming the error
          break;
        }
        sqlite3_sleep(10);
      }
      // A process killed (even kill -9) loses nothing committed in WAL mode with NORMAL; only a
      // power cut may drop the last generations, never corrupt the file.
      Exec(db_, path_, "PRAGMA synchronous = NORMAL");
    }
    Exec(db_, path_, "PRAGMA foreign_keys = ON");
    // Refuses every write, even of a file this process could write.
    if (!writable) Exec(db_, path_, "PRAGMA query_only = ON");
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

RunStore::~RunStore() { sqlite3_close(db_); }

void RunStore::CheckRun(int64_t run_id) const {
  Statement q(db_, path_, "SELECT count(*) FROM runs WHERE id = ?");
  q.Bind(1, run_id);
  q.Step();
  if (q.Int(0) == 0) throw std::invalid_argument(fmt::format("run {} is not in {}", run_id, path_));
}

bool RunStore::HasTags() const {
  Statement q(db_, path_,
              "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'tags'");
  q.Step();
  return q.Int(0) == 1;
}

void RunStore::ReadTags(std::vector<RunRecord>* runs) const {
  if (runs->empty() || !HasTags()) return;
  Statement q(db_, path_, "SELECT run_id, tag FROM tags ORDER BY run_id, position");
  while (q.Step()) {
    for (RunRecord& r : *runs) {
      if (r.id == q.Int(0)) r.tags.push_back(q.Text(1));
    }
  }
}

int64_t RunStore::ParseRunId(const std::string& text) {
  size_t used = 0;
  int64_t id = 0;
  try {
    id = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || id < 1) {
    throw std::invalid_argument(fmt::format("run id must be a positive integer, got '{}'", text));
  }
  return id;
}

int64_t RunStore::BeginSweep(const nlohmann::json& grid, const std::string& name) {
  Transaction t(db_, path_);
  Statement q(db_, path_, "INSERT INTO sweeps (name, created, grid) VALUES (?, ?, ?)");
  q.Bind(1, name).Bind(2, store::Now()).Bind(3, grid.dump()).Run();
  const int64_t id = sqlite3_last_insert_rowid(db_);
  t.Commit();
  return id;
}

nlohmann::json RunStore::Sweep(int64_t sweep_id) const {
  Statement q(db_, path_, "SELECT id, name, created, grid FROM sweeps WHERE id = ?");
  q.Bind(1, sweep_id);
  if (!q.Step()) throw std::invalid_argument(fmt::format("sweep {} is not in {}", sweep_id, path_));
  nlohmann::json j = {
      {"id", q.Int(0)}, {"name", q.Text(1)}, {"created", q.Text(2)}, {"grid", q.Json(3)}};
  Statement r(db_, path_, "SELECT id FROM runs WHERE sweep_id = ? ORDER BY id");
  r.Bind(1, sweep_id);
  j["runs"] = nlohmann::json::array();
  while (r.Step()) j["runs"].push_back(r.Int(0));
  return j;
}

}  // namespace evogait
