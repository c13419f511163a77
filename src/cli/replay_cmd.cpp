// `evogait replay RUN`: re-simulates a stored individual from the robot texts recorded with the
// run and checks that it scores exactly what was recorded (seed 002's reproduce_population).
// With --fitness or --set it asks "what if" instead: the same individual under changed settings
// (a sagging supply, less friction, longer episodes), with nothing to compare against.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common.hpp"
#include "evogait/fitness/fitness.hpp"
#include "evogait/run/recorded.hpp"

namespace evogait::cli {

void AddReplay(CLI::App& app, int& status) {
  struct Options {
    std::string run, db = kDefaultDbFile;
    int64_t rank = 1, individual = 0;
    bool json = false;
    std::string fitness;
    std::vector<std::string> sets;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "Re-simulate a recorded individual (default: the run's best) with the run's recorded "
      "robot, gait, fitness and seed, print its metrics and check that its fitness matches the "
      "recorded one exactly (exit status 1 when it does not); a live run's trial walks again "
      "from where the trials before it left the robot. With --fitness or --set, re-simulate it "
      "under those settings instead and print its metrics, with no check.");
  cmd->add_option("RUN", o->run, "Run id (see evogait runs)")->required();
  AddDbOption(*cmd, o->db);
  auto* rank = cmd->add_option("--rank", o->rank, "The K-th best individual of the run")
                   ->capture_default_str();
  cmd->add_option("--individual", o->individual, "An individual's id (evogait export lists them)")
      ->excludes(rank);
  cmd->add_option("--fitness", o->fitness,
                  "Score it with this fitness instead (" +
                      fmt::format("{}", fmt::join(evogait::FitnessNames(), ", ")) + ")");
  cmd->add_option("--set", o->sets,
                  "key=value settings over the run's own (as learn), e.g. fitness.torque=[0.9,0.9] "
                  "with --fitness robust for a supply sagged 10 %");
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->footer(
      "Examples:\n"
      "  # the best individual again, its fitness checked\n"
      "  evogait replay 3\n"
      "  # the second best\n"
      "  evogait replay 3 --rank 2\n"
      "  # individual 41\n"
      "  evogait replay 3 --individual 41");
  cmd->callback([o, cmd, &status] {
    const int64_t id = RunStore::ParseRunId(o->run);
    const RunStore store(o->db, RunStore::Mode::kExisting);
    const RunRecord run = store.Load(id);
    const IndividualRecord ind = cmd->count("--individual") > 0
                                     ? store.IndividualById(id, o->individual)
                                     : store.IndividualByRank(id, o->rank);
    LearnConfig config = LearnConfig::FromJson(run.config);
    const std::shared_ptr<const Robot> robot =
        RobotFromTexts(run.robot, run.model_text, run.toml_text);
    const bool what_if = cmd->count("--fitness") > 0 || !o->sets.empty();
    if (cmd->count("--fitness") > 0) {
      // The run's fitness settings belong to its fitness (run.fitness, as resolved): another
      // one starts from its own defaults (and the robot's [defaults.realism]).
      if (o->fitness != run.fitness) config.fitness_settings = nlohmann::json::object();
      config.fitness = o->fitness;
    }
    for (const std::string& s : o->sets) {
      // One recorded genome scored again: no optimizer is involved.
      if (s.rfind("optimizer.", 0) == 0) {
        throw std::invalid_argument(fmt::format(
            "replay --set: '{}' does not apply: a replay scores a recorded individual again, no "
            "optimizer runs (episode.KEY, fitness.KEY and gait.KEY apply)",
            s.substr(0, s.find('='))));
      }
      config.Set(s);
    }
    const ResolvedRun resolved = Resolve(config, robot);
    const Evaluation e = Reevaluate(resolved, store, ind);
    const bool match = e.fitness == ind.fitness;
    nlohmann::json j = {{"run_id", id},
                        {"individual", ind.id},
                        {"generation", ind.generation},
                        {"index", ind.index},
                        {"recorded_fitness", ind.fitness},
                        {"fitness", e.fitness},
                        {"flags", e.flags},
                        {"metrics", e.metrics.ToJson()}};
    if (what_if) {
      j["fitness_name"] = resolved.fitness();
      j["set"] = o->sets;
    } else {
      j["match"] = match;
    }
    if (o->json) {
      std::cout << j.dump(2) << "\n";
    } else if (what_if) {
      std::cout << fmt::format(
          "run {} individual {} (generation {}, index {}) under {}{}{}: fitness {} (recorded {} "
          "under the run's settings)\n",
          id, ind.id, ind.generation, ind.index, resolved.fitness(), o->sets.empty() ? "" : ", ",
          fmt::join(o->sets, ", "), e.fitness, ind.fitness);
    } else {
      std::cout << fmt::format(
          "run {} individual {} (generation {}, index {}): fitness {} (recorded {}){}\n", id,
          ind.id, ind.generation, ind.index, e.fitness, ind.fitness, match ? ", matches" : "");
    }
    if (!o->json) {
      for (const auto& [k, v] : j["metrics"].items()) {
        std::cout << fmt::format("  {:<24} {}\n", k, v.dump());
      }
    }
    if (!what_if && !match) {
      std::cerr << fmt::format(
          "evogait: replay: individual {} of run {} scores {} now but {} when recorded\n", ind.id,
          id, e.fitness, ind.fitness);
      status = 1;
      return;
    }
    status = 0;
  });
}

}  // namespace evogait::cli
