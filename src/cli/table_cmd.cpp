// `evogait table`: the papers' tables from recorded runs (seed 002 Appendix F, seed 000 Tables
// 3 and 4), as markdown, LaTeX or CSV on stdout.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common.hpp"
#include "evogait/store/store.hpp"
#include "evogait/store/table.hpp"

namespace evogait::cli {

void AddTable(CLI::App& app, int& status) {
  struct Options {
    std::vector<std::string> runs;
    std::string sweep, style, format = "markdown", db = kDefaultDbFile;
    double target = 2;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "table",
      "Print a paper's table from recorded runs. --style seed002: seed 002's Appendix F, one "
      "row per run: sigma0, lambda, mu (CMA-ES's resolved settings), Best f (the best fitness "
      "of the run's last generation, marked * when that individual was crawling), # "
      "Individuals (evaluations until the run stopped) and # Individuals for f >= TARGET "
      "(evaluations until the end of the first generation that reached it; N/A: never). "
      "--style seed000: seed 000's Tables 3 and 4, one table per group of runs with the same "
      "configuration except the seed: best, worst, average and SD (sample, n - 1) of the "
      "generations and the wall time to the first generation with f >= TARGET when --target is "
      "given (runs that never reach it are left out and counted in the caption), else to the "
      "run's stop.");
  cmd->add_option("RUNS", o->runs, "Run ids or ranges (3 5 7-12)");
  cmd->add_option("--sweep", o->sweep, "Every run of this sweep (after RUNS)");
  AddDbOption(*cmd, o->db);
  cmd->add_option("--style", o->style, "seed002 or seed000")->required();
  cmd->add_option("--format", o->format, "markdown, latex or csv")->capture_default_str();
  cmd->add_option("--target", o->target, "The fitness to reach (seed002 default 2)");
  cmd->footer(
      "Examples:\n"
      "  # seed 002's table of sweep 1\n"
      "  evogait table --sweep 1 --style seed002\n"
      "  # seed 000's tables of runs 3 to 8\n"
      "  evogait table 3-8 --style seed000 --target 2 --format latex");
  cmd->callback([o, cmd, &status] {
    if (o->style != "seed002" && o->style != "seed000") {
      throw std::invalid_argument(
          fmt::format("--style must be seed002 or seed000, got '{}'", o->style));
    }
    if (!std::isfinite(o->target)) {
      throw std::invalid_argument(
          fmt::format("--target must be a finite fitness, got {}", o->target));
    }
    const TableFormat format = ParseTableFormat(o->format);
    std::vector<int64_t> ids = ParseRunList(o->runs);
    const RunStore store(o->db, RunStore::Mode::kExisting);
    if (!o->sweep.empty()) {
      const int64_t sweep = RunStore::ParseRunId(o->sweep);
      const nlohmann::json listed = store.Sweep(sweep);  // kept: the loop reads into it
      for (const nlohmann::json& id : listed.at("runs")) {
        const int64_t run = id.get<int64_t>();
        if (std::find(ids.begin(), ids.end(), run) == ids.end()) ids.push_back(run);
      }
    }
    if (ids.empty()) throw std::invalid_argument("table: give run ids or --sweep ID");
    for (const int64_t id : ids) {
      const RunRecord run = store.Load(id);  // an unknown id is refused before any output
      if (run.status != "finished") {
        std::cerr << fmt::format("note: run {} is {}; its row shows it so far\n", id,
                                 StatusText(run));
      }
    }
    if (o->style == "seed002") {
      std::vector<Seed002Row> rows;
      for (const int64_t id : ids) rows.push_back(Seed002RowOf(store, id, o->target));
      std::cout << Seed002Table(rows, o->target, format);
    } else {
      const std::optional<double> target =
          cmd->count("--target") > 0 ? std::optional<double>(o->target) : std::nullopt;
      std::cout << Seed000Table(Seed000Groups(store, ids, target), target, format);
    }
    status = 0;
  });
}

}  // namespace evogait::cli
