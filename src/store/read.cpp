// The run database's reads: runs, generations, individuals, checkpoints.
#include <fmt/format.h>

#include <stdexcept>

#include "evogait/store/store.hpp"
#include "sqlite.hpp"

namespace evogait {
namespace {

using store::Statement;

constexpr const char* kRunColumns =
    "id, name, created, updated, version, status, stop_reason, sweep_id, seed, robot, gait, "
    "optimizer, fitness, parameter_names, generations, evaluations, episodes, best_fitness, "
    "best_speed, wall_s, summary";

constexpr const char* kIndividualColumns =
    "id, run_id, generation, idx, genome, normalized, fitness, episodes, fell, crawling, "
    "shuffling, sliding, straining, unstable, metrics";

// A stored record that does not read back (a damaged or hand-edited database) is bad input,
// named by file and run.
[[noreturn]] void Damaged(const Statement& q, int64_t run_id, const std::string& what,
                          const std::exception& e) {
  throw std::invalid_argument(
      fmt::format("{}: run {}'s stored {} does not read back ({}); the database is damaged: {}",
                  q.path(), run_id, what, e.what(), store::IntegrityHint(q.path())));
}

RunRecord ReadRun(const Statement& q, bool full) {
  RunRecord r;
  r.id = q.Int(0);
  try {
    r.name = q.Text(1);
    r.created = q.Text(2);
    r.updated = q.Text(3);
    r.version = q.Text(4);
    r.status = q.Text(5);
    r.stop_reason = q.Text(6);
    if (!q.IsNull(7)) r.sweep_id = q.Int(7);
    r.seed = static_cast<uint64_t>(q.Int(8));
    r.robot = q.Text(9);
    r.gait = q.Text(10);
    r.optimizer = q.Text(11);
    r.fitness = q.Text(12);
    r.parameter_names = q.Json(13).get<std::vector<std::string>>();
    r.generations = q.Int(14);
    r.evaluations = q.Int(15);
    r.episodes = q.Int(16);
    r.best_fitness = q.IsNull(17) ? 0 : q.Real(17);
    r.best_speed_mps = q.IsNull(18) ? 0 : q.Real(18);
    r.wall_s = q.Real(19);
    r.summary = q.Json(20);
    if (full) {
      r.config = q.Json(21);
      r.model_text = q.Text(22);
      r.toml_text = q.Text(23);
    }
  } catch (const nlohmann::json::exception& e) {
    Damaged(q, r.id, "record", e);
  }
  return r;
}

IndividualRecord ReadIndividual(const Statement& q) {
  IndividualRecord s;
  s.id = q.Int(0);
  s.run_id = q.Int(1);
  s.generation = q.Int(2);
  s.index = q.Int(3);
  try {
    s.genome = q.Json(4).get<std::vector<double>>();
    s.normalized = q.Json(5).get<std::vector<double>>();
    s.fitness = q.Real(6);
    s.episodes = static_cast<int>(q.Int(7));
    int column = 8;
    for (const char* flag : {"fell", "crawling", "shuffling", "sliding", "straining", "unstable"})
      s.flags[flag] = q.Int(column++) != 0;
    s.metrics = q.Json(14);
  } catch (const nlohmann::json::exception& e) {
    Damaged(q, s.run_id, fmt::format("individual {}", s.id), e);
  }
  return s;
}

}  // namespace

RunRecord RunStore::Load(int64_t run_id) const {
  const std::string sql =
      fmt::format("SELECT {}, config, model_text, toml_text FROM runs WHERE id = ?", kRunColumns);
  Statement q(db_, path_, sql.c_str());
  q.Bind(1, run_id);
  if (!q.Step()) throw std::invalid_argument(fmt::format("run {} is not in {}", run_id, path_));
  std::vector<RunRecord> run = {ReadRun(q, true)};
  ReadTags(&run);
  return std::move(run[0]);
}

std::vector<RunRecord> RunStore::Runs() const {
  const std::string sql = fmt::format("SELECT {} FROM runs ORDER BY id", kRunColumns);
  Statement q(db_, path_, sql.c_str());
  std::vector<RunRecord> runs;
  while (q.Step()) runs.push_back(ReadRun(q, false));
  ReadTags(&runs);
  return runs;
}

std::vector<GenerationStats> RunStore::Generations(int64_t run_id, int64_t after) const {
  CheckRun(run_id);
  std::vector<GenerationStats> out;
  Statement q(db_, path_,
              "SELECT generation, evaluations, best_fitness, best_speed, generation_best, "
              "generation_mean, generation_sd, wall_s, evaluations_per_s FROM generations WHERE "
              "run_id = ? AND generation > ? ORDER BY generation");
  q.Bind(1, run_id).Bind(2, after);
  while (q.Step()) {
    GenerationStats g;
    g.generation = q.Int(0);
    g.evaluations = q.Int(1);
    g.best_fitness = q.Real(2);
    g.best_speed_mps = q.Real(3);
    g.generation_best = q.Real(4);
    g.generation_mean = q.Real(5);
    g.generation_sd = q.Real(6);
    g.wall_s = q.Real(7);
    g.evaluations_per_s = q.Real(8);
    out.push_back(g);
  }
  Statement s(db_, path_,
              "SELECT generation, name, value FROM optimizer_stats WHERE run_id = ? AND "
              "generation > ? ORDER BY generation");
  s.Bind(1, run_id).Bind(2, after);
  size_t i = 0;
  while (s.Step()) {
    while (i < out.size() && out[i].generation < s.Int(0)) ++i;
    if (i < out.size() && out[i].generation == s.Int(0)) out[i].stats[s.Text(1)] = s.Real(2);
  }
  return out;
}

std::vector<IndividualRecord> RunStore::Individuals(int64_t run_id) const {
  CheckRun(run_id);
  const std::string sql = fmt::format(
      "SELECT {} FROM individuals WHERE run_id = ? ORDER BY generation, idx", kIndividualColumns);
  Statement q(db_, path_, sql.c_str());
  q.Bind(1, run_id);
  std::vector<IndividualRecord> out;
  while (q.Step()) out.push_back(ReadIndividual(q));
  return out;
}

IndividualRecord RunStore::IndividualByRank(int64_t run_id, int64_t rank) const {
  CheckRun(run_id);
  Statement c(db_, path_, "SELECT count(*) FROM individuals WHERE run_id = ?");
  c.Bind(1, run_id);
  c.Step();
  const int64_t n = c.Int(0);
  if (n == 0) {
    throw std::invalid_argument(fmt::format(
        "run {} has no individuals yet (it stopped before its first generation was complete)",
        run_id));
  }
  if (rank < 1 || rank > n) {
    throw std::invalid_argument(fmt::format(
        "--rank must be in [1, {}] (run {} has {} individuals), got {}", n, run_id, n, rank));
  }
  const std::string sql = fmt::format(
      "SELECT {} FROM individuals WHERE run_id = ? ORDER BY fitness DESC, id LIMIT 1 OFFSET ?",
      kIndividualColumns);
  Statement q(db_, path_, sql.c_str());
  q.Bind(1, run_id).Bind(2, rank - 1);
  q.Step();
  return ReadIndividual(q);
}

IndividualRecord RunStore::IndividualById(int64_t run_id, int64_t id) const {
  CheckRun(run_id);
  const std::string sql =
      fmt::format("SELECT {} FROM individuals WHERE run_id = ? AND id = ?", kIndividualColumns);
  Statement q(db_, path_, sql.c_str());
  q.Bind(1, run_id).Bind(2, id);
  if (!q.Step()) {
    throw std::invalid_argument(
        fmt::format("--individual: run {} has no individual {}", run_id, id));
  }
  return ReadIndividual(q);
}

std::optional<IndividualRecord> RunStore::BestOfGeneration(int64_t run_id,
                                                           int64_t generation) const {
  CheckRun(run_id);
  const std::string sql = fmt::format(
      "SELECT {} FROM individuals WHERE run_id = ? AND generation = ? ORDER BY fitness DESC, id "
      "LIMIT 1",
      kIndividualColumns);
  Statement q(db_, path_, sql.c_str());
  q.Bind(1, run_id).Bind(2, generation);
  if (!q.Step()) return std::nullopt;
  return ReadIndividual(q);
}

CheckpointRecord RunStore::Checkpoint(int64_t run_id, int64_t generation) const {
  CheckRun(run_id);
  Statement q(db_, path_,
              generation < 0 ? "SELECT generation, optimizer_state, loop FROM checkpoints WHERE "
                               "run_id = ? ORDER BY generation DESC LIMIT 1"
                             : "SELECT generation, optimizer_state, loop FROM checkpoints WHERE "
                               "run_id = ? AND generation = ?");
  q.Bind(1, run_id);
  if (generation >= 0) q.Bind(2, generation);
  CheckpointRecord cp;
  if (q.Step()) {
    cp.generation = q.Int(0);
    try {
      cp.optimizer_state = q.Json(1);
      cp.loop = q.Json(2);
    } catch (const nlohmann::json::exception& e) {
      Damaged(q, run_id, fmt::format("checkpoint of generation {}", cp.generation), e);
    }
  } else if (generation > 0) {
    throw std::invalid_argument(
        fmt::format("run {} has no checkpoint of generation {}", run_id, generation));
  }
  return cp;
}

nlohmann::json RunRowJson(const RunRecord& r) {
  return {{"id", r.id},
          {"name", r.name},
          {"created", r.created},
          {"updated", r.updated},
          {"robot", r.robot},
          {"gait", r.gait},
          {"optimizer", r.optimizer},
          {"fitness", r.fitness},
          {"seed", r.seed},
          {"generations", r.generations},
          {"evaluations", r.evaluations},
          {"episodes", r.episodes},
          {"best_fitness", r.best_fitness},
          {"best_speed_mps", r.best_speed_mps},
          {"wall_s", r.wall_s},
          {"status", r.status},
          {"stop_reason", r.stop_reason},
          {"sweep_id", r.sweep_id ? nlohmann::json(*r.sweep_id) : nlohmann::json()},
          {"tags", r.tags},
          {"version", r.version}};
}

}  // namespace evogait
