// `evogait runs`: the runs recorded in the database, one line each; sorted, filtered, cut
// short; `runs rm RUN` removes one.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common.hpp"
#include "evogait/core/suggest.hpp"
#include "evogait/store/store.hpp"

namespace evogait::cli {
namespace {

// A row's value under KEY of runs --json, as text for --filter ("" for null).
std::string Text(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

std::vector<std::string> Keys(const nlohmann::json& row) {
  std::vector<std::string> keys;
  for (const auto& [k, v] : row.items()) keys.push_back(k);
  return keys;
}

void CheckKey(const std::string& option, const std::string& key,
              const std::vector<std::string>& keys) {
  if (std::find(keys.begin(), keys.end(), key) != keys.end()) return;
  throw std::invalid_argument(fmt::format("{}: no key '{}'{} (keys: {})", option, key,
                                          DidYouMean(key, keys), fmt::join(keys, ", ")));
}

}  // namespace

void AddRuns(CLI::App& app, int& status) {
  struct Options {
    std::string db = kDefaultDbFile;
    bool json = false;
    std::string sort;
    std::vector<std::string> filters;
    int64_t limit = 0;
    // runs rm, runs tag
    std::string rm_run, tag_run, tag;
    bool yes = false, force = false, untag = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "runs",
      "List the recorded runs: id, name, robot, gait, optimizer, evaluations, best fitness, best "
      "speed, status (a run whose process died shows as 'running or killed' until resumed). "
      "--sort, --filter and --limit take the keys of runs --json.");
  AddDbOption(*cmd, o->db);
  cmd->add_flag("--json", o->json, "Print a JSON array of the runs");
  cmd->add_option("--sort", o->sort,
                  "Order by KEY (id, name, created, robot, best_fitness, best_speed_mps, "
                  "evaluations, wall_s, ...); --sort=-KEY for the largest first");
  cmd->add_option("--filter", o->filters,
                  "KEY=VALUE: only runs whose KEY is VALUE (robot=darwin, status=finished, "
                  "sweep_id=2, tags=baseline: a tag among its tags); repeatable, all must hold");
  cmd->add_option("--limit", o->limit, "At most N runs (after sorting and filtering)");
  cmd->footer(
      "Examples:\n"
      "  # the five best runs\n"
      "  evogait runs --sort=-best_fitness --limit 5\n"
      "  # finished darwin runs\n"
      "  evogait runs --filter robot=darwin --filter status=finished\n"
      "  # remove run 3 and all it recorded\n"
      "  evogait runs rm 3 --yes\n"
      "  # tag run 3, then list the runs tagged so\n"
      "  evogait runs tag 3 baseline && evogait runs --filter tags=baseline");
  cmd->require_subcommand(0, 1);

  CLI::App* rm = cmd->add_subcommand(
      "rm",
      "Remove a run and everything recorded of it (generations, individuals, checkpoints) in "
      "one transaction; says how many individuals went with it. Needs --yes; a run still "
      "'running or killed' also needs --force (its process may be writing it).");
  rm->add_option("RUN", o->rm_run, "Run id")->required();
  AddDbOption(*rm, o->db);
  rm->add_flag("--yes", o->yes, "Remove it (without, nothing is removed)");
  rm->add_flag("--force", o->force, "Also a run whose status is running (or killed)");
  rm->callback([o, &status] {
    const int64_t id = RunStore::ParseRunId(o->rm_run);
    RunStore store(o->db, RunStore::Mode::kExisting);
    const RunRecord run = store.Load(id);
    if (!o->yes) {
      throw std::invalid_argument(
          fmt::format("runs rm: removes run {} ('{}', {} evaluations) from {} for good: add --yes",
                      id, Printable(run.name), run.evaluations, o->db));
    }
    if (run.status == "running" && !o->force) {
      throw std::invalid_argument(fmt::format(
          "runs rm: run {} is running or was killed (its process may still be writing it): "
          "add --force to remove it anyway",
          id));
    }
    const int64_t individuals = store.RemoveRun(id);
    std::cerr << fmt::format("removed run {} ('{}') and its {} individuals from {}\n", id,
                             Printable(run.name), individuals, o->db);
    status = 0;
  });

  CLI::App* tag = cmd->add_subcommand(
      "tag", "Tag a run (runs shows tags in --json; --filter tags=TAG keeps the runs with it)");
  tag->add_option("RUN", o->tag_run, "Run id")->required();
  tag->add_option("TAG", o->tag, "1 to 64 characters, no spaces")->required();
  AddDbOption(*tag, o->db);
  tag->add_flag("--remove", o->untag, "Take the tag off instead");
  tag->callback([o, &status] {
    const int64_t id = RunStore::ParseRunId(o->tag_run);
    RunStore store(o->db, RunStore::Mode::kExisting);
    const bool changed = store.TagRun(id, o->tag, o->untag);
    std::cerr << fmt::format("run {} {} '{}'\n", id,
                             o->untag ? (changed ? "untagged" : "did not have the tag")
                                      : (changed ? "tagged" : "already tagged"),
                             Printable(o->tag));
    status = 0;
  });

  cmd->callback([o, cmd, &status] {
    if (!cmd->get_subcommands().empty()) return;  // runs rm or runs tag did the work
    const RunStore store(o->db, RunStore::Mode::kExisting);
    std::vector<RunRecord> runs = store.Runs();
    std::vector<nlohmann::json> rows;
    for (const RunRecord& r : runs) rows.push_back(RunRowJson(r));
    const std::vector<std::string> keys = Keys(RunRowJson(RunRecord{}));
    // Filters, then the order, then the limit; each key checked before anything is printed.
    std::vector<size_t> order;
    for (size_t i = 0; i < rows.size(); ++i) order.push_back(i);
    for (const std::string& f : o->filters) {
      const size_t eq = f.find('=');
      if (eq == std::string::npos || eq == 0) {
        throw std::invalid_argument(fmt::format("--filter must be KEY=VALUE, got '{}'", f));
      }
      const std::string key = f.substr(0, eq), value = f.substr(eq + 1);
      CheckKey("--filter", key, keys);
      // A list (tags) holds VALUE; anything else reads VALUE.
      std::erase_if(order, [&](size_t i) {
        const nlohmann::json& v = rows[i][key];
        if (v.is_array()) {
          return std::none_of(v.begin(), v.end(),
                              [&](const nlohmann::json& x) { return Text(x) == value; });
        }
        return Text(v) != value;
      });
    }
    if (!o->sort.empty()) {
      const bool descending = o->sort[0] == '-';
      const std::string key = descending ? o->sort.substr(1) : o->sort;
      CheckKey("--sort", key, keys);
      // Numbers by value, text by text, nulls last; ties keep the id order.
      std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        const nlohmann::json &x = rows[a][key], &y = rows[b][key];
        if (x.is_null() || y.is_null()) return !x.is_null() && y.is_null();
        if (x.is_number() && y.is_number()) {
          return descending ? x.get<double>() > y.get<double>() : x.get<double>() < y.get<double>();
        }
        return descending ? Text(x) > Text(y) : Text(x) < Text(y);
      });
    }
    if (o->limit < 0) {
      throw std::invalid_argument(fmt::format("--limit must be >= 0, got {}", o->limit));
    }
    if (o->limit > 0 && order.size() > static_cast<size_t>(o->limit)) order.resize(o->limit);
    if (o->json) {
      nlohmann::json j = nlohmann::json::array();
      for (size_t i : order) j.push_back(rows[i]);
      std::cout << j.dump(2) << "\n";
    } else {
      // The name column as wide as the longest name (sweep runs carry their settings); names
      // and robots as a terminal can show them (a name is whatever the user gave).
      size_t w = 4;
      for (size_t i : order) w = std::max(w, Printable(runs[i].name).size());
      std::cout << fmt::format("{:>4}  {:<{}} {:<10} {:<14} {:<11} {:>6} {:>9} {:>8}  {}\n", "id",
                               "name", w, "robot", "gait", "optimizer", "evals", "best f", "m/s",
                               "status");
      for (size_t i : order) {
        const RunRecord& r = runs[i];
        std::cout << fmt::format(
            "{:>4}  {:<{}} {:<10} {:<14} {:<11} {:>6} {:>9.4f} {:>8.3f}  {}\n", r.id,
            Printable(r.name), w, Printable(r.robot), r.gait, r.optimizer, r.evaluations,
            r.best_fitness, r.best_speed_mps,
            StatusText(r) + (r.stop_reason.empty() ? "" : " (" + r.stop_reason + ")"));
      }
      if (runs.empty()) std::cerr << fmt::format("no runs in {}\n", o->db);
    }
    status = 0;
  });
}

}  // namespace evogait::cli
