#include "evogait/run/recorded.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "evogait/eval/learn.hpp"
#include "evogait/eval/live.hpp"
#include "evogait/run/outputs.hpp"

namespace evogait {
namespace {

// How a report names a run recorded in a database: "name #id".
std::string NameWithId(const std::string& name, int64_t id) {
  return fmt::format("{} #{}", name.empty() ? "run" : name, id);
}

}  // namespace

RecordedRun LoadRecordedRun(const RunStore& store, int64_t run_id, int64_t rank) {
  RecordedRun run;
  RunRecord& r = run.record;
  r = store.Load(run_id);
  // A run stopped inside its first generation has no best yet: as far as it got is its record.
  if (r.generations > 0 || rank != 1) r.best = store.IndividualByRank(run_id, rank);
  r.log = store.Generations(run_id);
  run.label = NameWithId(r.name, run_id);
  if (rank != 1) run.label += fmt::format(" rank {}", rank);
  if (!r.summary.is_object()) {
    // Killed or still running: what its counters say so far, RunSummary()'s keys.
    const IndividualRecord top = !r.best     ? IndividualRecord{}
                                 : rank == 1 ? *r.best
                                             : store.IndividualByRank(run_id, 1);
    const nlohmann::json& m = top.metrics;
    r.summary = {{"best_fitness", top.fitness},
                 {"best_speed_mps", m.value("mean_speed", 0.0)},
                 {"fell", m.value("fell", false)},
                 {"stood_up", m.value("stood_up", false)},
                 {"time_to_stand_s", m.value("time_to_stand", 0.0)},
                 {"non_foot_contact", m.value("non_foot_contact", 0.0)},
                 {"evaluations", r.evaluations},
                 {"episodes", r.episodes},
                 {"wall_s", r.wall_s},
                 {"stop_reason", r.stop_reason.empty() ? r.status : r.stop_reason},
                 {"robot", r.robot},
                 {"gait", r.gait},
                 {"optimizer", r.optimizer},
                 {"fitness", r.fitness}};
  }
  r.summary["run_id"] = run_id;
  if (rank != 1) r.summary["rank"] = rank;
  run.resolved = ResolveRecord(r);
  return run;
}

RecordedRun LoadRecordedRun(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path file = fs::path(dir) / "run.json";
  if (!fs::is_directory(dir)) {
    throw std::invalid_argument(
        fmt::format("'{}' is not a folder (give learn's --out folder)", dir));
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw std::invalid_argument(
        fmt::format("'{}' has no run.json: not an output folder of evogait learn", dir));
  }
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(fmt::format("{}: not valid JSON: {}", file.string(), e.what()));
  }
  RecordedRun run;
  run.record = RunFromJson(j, file.string());
  // "name #id" as for a run of the database; a run learned with --no-db has no id: the folder
  // as given tells two of the same name apart.
  std::string folder = fs::path(dir).lexically_normal().string();
  while (folder.size() > 1 && folder.back() == '/') folder.pop_back();
  if (folder.empty() || folder == ".") folder = fs::absolute(dir).filename().string();
  const std::string folder_name = fs::path(folder).filename().string();
  const int64_t run_id =
      j.value("run_id", nlohmann::json()).is_number_integer() ? j.at("run_id").get<int64_t>() : 0;
  if (run_id > 0) {
    run.record.id = run_id;
    run.label = NameWithId(run.record.name, run_id);
  } else if (run.record.name.empty() || run.record.name == folder_name) {
    run.label = folder;  // run.json of earlier versions: "name" held the folder's name
  } else {
    run.label = fmt::format("{} ({})", run.record.name, folder);
  }
  run.resolved = ResolveRecord(run.record);
  return run;
}

Evaluation Reevaluate(const ResolvedRun& run, const RunStore& store,
                      const IndividualRecord& individual) {
  if (run.setup.live.enabled) {
    LiveSession session(run.setup.task, run.setup.live);
    if (individual.generation > 1) {
      const CheckpointRecord before =
          store.Checkpoint(individual.run_id, individual.generation - 1);
      session.Restore(before.loop.at("live"));
    }
    for (const IndividualRecord& earlier : store.Individuals(individual.run_id)) {
      if (earlier.generation == individual.generation && earlier.index < individual.index) {
        session.Trial(earlier.genome);
      }
    }
    return session.Trial(individual.genome);
  }
  Evaluator evaluator(run.setup.task, 1, run.setup.seed);
  // The evaluator's generation counts from 0, the store's from 1.
  return evaluator.EvaluateOne(individual.genome, individual.generation - 1, individual.index);
}

}  // namespace evogait
