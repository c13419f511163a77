// The run database's writes: a run begun, one transaction per generation, the end of a run.
#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "evogait/core/version.hpp"
#include "evogait/store/store.hpp"
#include "sqlite.hpp"

namespace evogait {
namespace {

using store::Statement;
using store::Transaction;

bool Flag(const nlohmann::json& flags, const char* name) {
  return flags.is_object() && flags.value(name, false);
}

}  // namespace

int64_t RunStore::BeginRun(const RunRecord& s) {
  Transaction t(db_, path_);
  Statement q(db_, path_,
              "INSERT INTO runs (name, created, updated, version, status, sweep_id, seed, config, "
              "robot, gait, optimizer, fitness, parameter_names, model_text, toml_text) VALUES "
              "(?, ?, ?, ?, 'running', ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  const std::string now = store::Now();
  q.Bind(1, s.name).Bind(2, now).Bind(3, now).Bind(4, std::string(kVersion));
  if (s.sweep_id) {
    q.Bind(5, *s.sweep_id);
  } else {
    q.BindNull(5);
  }
  q.Bind(6, static_cast<int64_t>(s.seed)).Bind(7, s.config.dump());
  q.Bind(8, s.robot).Bind(9, s.gait).Bind(10, s.optimizer).Bind(11, s.fitness);
  q.Bind(12, nlohmann::json(s.parameter_names).dump()).Bind(13, s.model_text).Bind(14, s.toml_text);
  q.Run();
  const int64_t id = sqlite3_last_insert_rowid(db_);
  t.Commit();
  return id;
}

void RunStore::RecordGeneration(int64_t run_id, const GenerationStats& g,
                                const std::vector<IndividualRecord>& individuals,
                                const CheckpointRecord& checkpoint, int64_t episodes,
                                const std::vector<std::string>& stop_reasons) {
  Transaction t(db_, path_);
  {
    // Generations only move forward: a second process resuming a run that is still being
    // written is refused here instead of interleaving with it.
    Statement q(db_, path_, "SELECT generations FROM runs WHERE id = ?");
    q.Bind(1, run_id);
    if (!q.Step()) throw std::invalid_argument(fmt::format("run {} is not in {}", run_id, path_));
    if (q.Int(0) >= g.generation) {
      throw std::invalid_argument(fmt::format(
          "run {} already has {} generations recorded, this process is at generation {}: is "
          "another process writing it?",
          run_id, q.Int(0), g.generation));
    }
  }
  {
    Statement q(db_, path_,
                "INSERT INTO generations (run_id, generation, evaluations, best_fitness, "
                "best_speed, generation_best, generation_mean, generation_sd, wall_s, "
                "evaluations_per_s) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    q.Bind(1, run_id).Bind(2, g.generation).Bind(3, g.evaluations).Bind(4, g.best_fitness);
    q.Bind(5, g.best_speed_mps).Bind(6, g.generation_best).Bind(7, g.generation_mean);
    q.Bind(8, g.generation_sd).Bind(9, g.wall_s).Bind(10, g.evaluations_per_s).Run();
  }
  {
    Statement q(db_, path_,
                "INSERT INTO individuals (run_id, generation, idx, genome, normalized, fitness, "
                "episodes, fell, crawling, shuffling, sliding, straining, unstable, metrics) "
                "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    for (size_t i = 0; i < individuals.size(); ++i) {
      const IndividualRecord& e = individuals[i];
      q.Bind(1, run_id).Bind(2, g.generation).Bind(3, static_cast<int64_t>(i));
      q.Bind(4, nlohmann::json(e.genome).dump()).Bind(5, nlohmann::json(e.normalized).dump());
      q.Bind(6, e.fitness).Bind(7, e.episodes);
      int column = 8;
      for (const char* flag : {"fell", "crawling", "shuffling", "sliding", "straining", "unstable"})
        q.Bind(column++, Flag(e.flags, flag));
      q.Bind(14, e.metrics.dump()).Run();
    }
  }
  {
    Statement q(
        db_, path_,
        "INSERT INTO optimizer_stats (run_id, generation, name, value) VALUES (?, ?, ?, ?)");
    for (const auto& [name, value] : g.stats) {
      q.Bind(1, run_id).Bind(2, g.generation).Bind(3, name).Bind(4, value).Run();
    }
  }
  {
    Statement q(db_, path_,
                "INSERT INTO checkpoints (run_id, generation, optimizer_state, loop) VALUES (?, "
                "?, ?, ?)");
    q.Bind(1, run_id).Bind(2, g.generation).Bind(3, checkpoint.optimizer_state.dump());
    q.Bind(4, checkpoint.loop.dump()).Run();
  }
  {
    const bool stopping = !stop_reasons.empty();
    Statement q(db_, path_,
                "UPDATE runs SET generations = ?, evaluations = ?, episodes = ?, best_fitness = ?, "
                "best_speed = ?, wall_s = ?, updated = ?, status = CASE WHEN ? THEN 'finished' "
                "ELSE status END, stop_reason = ? WHERE id = ?");
    q.Bind(1, g.generation).Bind(2, g.evaluations).Bind(3, episodes);
    q.Bind(4, g.best_fitness).Bind(5, g.best_speed_mps).Bind(6, g.wall_s);
    q.Bind(7, store::Now()).Bind(8, stopping);
    q.Bind(9, fmt::format("{}", fmt::join(stop_reasons, ","))).Bind(10, run_id).Run();
    if (sqlite3_changes(db_) != 1) {
      throw std::invalid_argument(fmt::format("run {} is not in {}", run_id, path_));
    }
  }
  t.Commit();
}

void RunStore::FinishRun(int64_t run_id, const nlohmann::json& summary,
                         const std::string& stop_reason) {
  Transaction t(db_, path_);
  Statement q(db_, path_,
              "UPDATE runs SET status = ?, stop_reason = ?, summary = ?, updated = ? WHERE id = ?");
  const std::string status = stop_reason == "Interrupted" ? "interrupted" : "finished";
  q.Bind(1, status).Bind(2, stop_reason).Bind(3, summary.dump()).Bind(4, store::Now());
  q.Bind(5, run_id).Run();
  if (sqlite3_changes(db_) != 1) {
    throw std::invalid_argument(fmt::format("run {} is not in {}", run_id, path_));
  }
  t.Commit();
}

void RunStore::MarkResumed(int64_t run_id) {
  Transaction t(db_, path_);
  Statement q(db_, path_,
              "UPDATE runs SET status = 'running', stop_reason = '', summary = NULL, updated = ? "
              "WHERE id = ?");
  q.Bind(1, store::Now()).Bind(2, run_id).Run();
  if (sqlite3_changes(db_) != 1) {
    throw std::invalid_argument(fmt::format("run {} is not in {}", run_id, path_));
  }
  t.Commit();
}

int64_t RunStore::RemoveRun(int64_t run_id) {
  Transaction t(db_, path_);
  int64_t individuals = 0;
  {
    Statement count(db_, path_, "SELECT count(*) FROM individuals WHERE run_id = ?");
    count.Bind(1, run_id);
    if (count.Step()) individuals = count.Int(0);
  }
  for (const char* sql :
       {"DELETE FROM individuals WHERE run_id = ?", "DELETE FROM generations WHERE run_id = ?",
        "DELETE FROM optimizer_stats WHERE run_id = ?",
        "DELETE FROM checkpoints WHERE run_id = ?"}) {
    Statement q(db_, path_, sql);
    q.Bind(1, run_id).Run();
  }
  if (HasTags()) {
    Statement tags(db_, path_, "DELETE FROM tags WHERE run_id = ?");
    tags.Bind(1, run_id).Run();
  }
  Statement q(db_, path_, "DELETE FROM runs WHERE id = ?");
  q.Bind(1, run_id).Run();
  if (sqlite3_changes(db_) != 1) {
    throw std::invalid_argument(fmt::format("run {} is not in {}", run_id, path_));
  }
  t.Commit();
  return individuals;
}

bool RunStore::TagRun(int64_t run_id, const std::string& tag, bool remove) {
  const bool bad_char = std::any_of(tag.begin(), tag.end(), [](char c) {
    return static_cast<unsigned char>(c) <= ' ' || c == 0x7f;
  });
  if (tag.empty() || tag.size() > 64 || bad_char) {
    throw std::invalid_argument(
        fmt::format("TAG must be 1 to 64 characters without spaces or control characters, got {}",
                    nlohmann::json(tag).dump()));
  }
  Transaction t(db_, path_);
  CheckRun(run_id);
  store::Exec(db_, path_, store::kTagsTable);
  Statement q(db_, path_,
              remove ? "DELETE FROM tags WHERE run_id = ? AND tag = ?"
                     : "INSERT OR IGNORE INTO tags (run_id, tag, position) VALUES (?, ?, "
                       "(SELECT count(*) FROM tags WHERE run_id = ?1))");
  q.Bind(1, run_id).Bind(2, tag).Run();
  const bool changed = sqlite3_changes(db_) > 0;
  t.Commit();
  return changed;
}

}  // namespace evogait
