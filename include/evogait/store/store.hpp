#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "evogait/store/records.hpp"

struct sqlite3;

namespace evogait {

// The run database: one SQLite file, by default evogait.db in the working folder, that
// remembers every run: its configuration, the robot's model and robot.toml as they were when it
// began, every generation, every individual, the optimizer's stats() and a checkpoint (State(),
// RNG included) after every generation. WAL mode with a busy timeout, so several processes may
// write one file at once; one transaction per generation, so a process killed at any moment
// leaves only complete generations behind. The store only records.
inline constexpr int kStoreSchemaVersion = 1;
inline constexpr const char* kDefaultDbFile = "evogait.db";

class RunStore {
 public:
  enum class Mode {
    kCreate,    // create the file (and the schema) when missing: `evogait learn`
    kExisting,  // the file must exist: `runs`, `show`, `resume`, ...
    kReadOnly,  // the file must exist and is never written, whatever its permissions: `dashboard`
  };
  // Opens (or creates) the database. Throws std::invalid_argument, leaving the file as it was,
  // for a file that is not an evogait database, one of a newer schema, one missing in
  // kExisting mode, or one that cannot be written (kCreate).
  explicit RunStore(const std::string& path, Mode mode = Mode::kCreate);
  ~RunStore();
  RunStore(const RunStore&) = delete;
  RunStore& operator=(const RunStore&) = delete;

  const std::string& path() const { return path_; }

  // A sweep: a grid of settings whose runs carry its id (RunRecord::sweep_id).
  int64_t BeginSweep(const nlohmann::json& grid, const std::string& name = "");
  nlohmann::json Sweep(int64_t sweep_id) const;  // {"id", "name", "created", "grid", "runs"}

  // Records a new run with status "running" from the record's name, sweep_id, seed, config,
  // names, parameter names and robot texts; returns its id.
  int64_t BeginRun(const RunRecord& run);
  // One transaction: the generation's statistics, its individuals, the optimizer's stats, the
  // checkpoint and the run's counters; with stop_reasons the run is marked finished in the same
  // transaction (its summary follows with FinishRun()). Nothing of it is visible when the
  // process dies before the commit. Throws when the run already has this generation (another
  // process writing it).
  void RecordGeneration(int64_t run_id, const GenerationStats& stats,
                        const std::vector<IndividualRecord>& individuals,
                        const CheckpointRecord& checkpoint, int64_t episodes,
                        const std::vector<std::string>& stop_reasons);
  // The end of a run: status "finished" (or "interrupted" when the stop reason is Interrupted),
  // the stop reason and the final summary.
  void FinishRun(int64_t run_id, const nlohmann::json& summary, const std::string& stop_reason);
  // A run taken up again by `evogait resume`: status back to "running".
  void MarkResumed(int64_t run_id);
  // Removes a run and everything recorded of it (generations, individuals, optimizer stats,
  // checkpoints) in one transaction; returns how many individuals went with it. Throws
  // std::invalid_argument "run 7 is not in evogait.db" for an unknown id.
  int64_t RemoveRun(int64_t run_id);
  // Adds `tag` to a run (again: no change), or removes it; returns whether anything changed.
  // Tags live in a table of their own, made when the first is given, so that a database
  // stays readable by an evogait that has none. Throws std::invalid_argument for an unknown
  // run, or a tag that is empty, longer than 64 characters or holds spaces or control
  // characters.
  bool TagRun(int64_t run_id, const std::string& tag, bool remove = false);

  // Throws std::invalid_argument "run 7 is not in evogait.db" for an unknown id.
  RunRecord Load(int64_t run_id) const;
  std::vector<RunRecord> Runs() const;  // by id; without the robot texts and configuration
  // The generations after `after` (0: all), in order, with the optimizer's stats.
  std::vector<GenerationStats> Generations(int64_t run_id, int64_t after = 0) const;
  std::vector<IndividualRecord> Individuals(int64_t run_id) const;  // by generation, index
  // The K-th best individual (1: the best; ties by id); throws naming the rank and the count.
  IndividualRecord IndividualByRank(int64_t run_id, int64_t rank) const;
  IndividualRecord IndividualById(int64_t run_id, int64_t id) const;
  // The best individual of one generation (ties by id); none when the generation has none.
  std::optional<IndividualRecord> BestOfGeneration(int64_t run_id, int64_t generation) const;
  // The checkpoint of the last complete generation (generation < 0) or of one generation;
  // generation 0 means nothing was recorded yet.
  CheckpointRecord Checkpoint(int64_t run_id, int64_t generation = -1) const;

  // Reads a run id given on the command line ("7"); throws "run id must be a positive
  // integer, got 'x'".
  static int64_t ParseRunId(const std::string& text);

 private:
  void CheckRun(int64_t run_id) const;
  bool HasTags() const;  // the tags table exists
  void ReadTags(std::vector<RunRecord>* runs) const;

  std::string path_;
  sqlite3* db_ = nullptr;
};

}  // namespace evogait
