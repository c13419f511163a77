// `evogait show RUN`: one run's configuration, summary, stop reason and best genome.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "common.hpp"
#include "evogait/store/store.hpp"

namespace evogait::cli {

void AddShow(CLI::App& app, int& status) {
  struct Options {
    std::string run, db = kDefaultDbFile;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "show", "Show one recorded run: configuration, summary, stop reason and best genome.");
  cmd->add_option("RUN", o->run, "Run id (see evogait runs)")->required();
  AddDbOption(*cmd, o->db);
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->footer(
      "Examples:\n"
      "  # run 3: configuration, summary, best genome\n"
      "  evogait show 3\n"
      "  # the same as JSON\n"
      "  evogait show 3 --json");
  cmd->callback([o, &status] {
    const int64_t id = RunStore::ParseRunId(o->run);
    const RunStore store(o->db, RunStore::Mode::kExisting);
    const RunRecord r = store.Load(id);
    nlohmann::json best;
    if (r.generations > 0) {
      const IndividualRecord b = store.IndividualByRank(id, 1);
      nlohmann::json genome = nlohmann::json::object();
      for (size_t i = 0; i < b.genome.size() && i < r.parameter_names.size(); ++i) {
        genome[r.parameter_names[i]] = b.genome[i];
      }
      best = {{"individual", b.id},        {"generation", b.generation}, {"index", b.index},
              {"fitness", b.fitness},      {"flags", b.flags},           {"genome", genome},
              {"genome_vector", b.genome}, {"metrics", b.metrics}};
    }
    if (o->json) {
      nlohmann::json j = RunRowJson(r);
      j["config"] = r.config;
      j["summary"] = r.summary;
      j["best"] = best;
      std::cout << j.dump(2) << "\n";
      status = 0;
      return;
    }
    std::cout << fmt::format("run {}: {}  ({}, created {}, evogait {})\n", r.id, Printable(r.name),
                             StatusText(r), r.created, r.version);
    if (r.status == "running") {
      std::cout << fmt::format(
          "  its process may have died: evogait resume {} continues it (a live run's "
          "'updated' time keeps moving: {})\n",
          r.id, r.updated);
    }
    std::cout << fmt::format("robot {}, gait {}, optimizer {}, fitness {}, seed {}\n", r.robot,
                             r.gait, r.optimizer, r.fitness, r.seed);
    std::cout << fmt::format(
        "{} generations, {} evaluations, {} episodes, {:.1f} s; best fitness {:.6f}, {:.3f} "
        "m/s; stop reason: {}\n",
        r.generations, r.evaluations, r.episodes, r.wall_s, r.best_fitness, r.best_speed_mps,
        r.stop_reason.empty() ? "none yet" : r.stop_reason);
    if (!best.is_null()) {
      std::cout << fmt::format("best: individual {} (generation {}, index {})\n",
                               best["individual"].get<int64_t>(), best["generation"].get<int64_t>(),
                               best["index"].get<int64_t>());
      for (const auto& [k, v] : best["genome"].items()) {
        std::cout << fmt::format("  {:<24} {}\n", k, v.dump());
      }
    }
    std::cout << "configuration:\n" << r.config.dump(2) << "\n";
    status = 0;
  });
}

}  // namespace evogait::cli
