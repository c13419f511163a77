// `evogait sweep`: runs a grid of settings with repeats (seed 002's sweep.py over sigma0,
// lambda and mu), every run recorded in the run database as one sweep; --resume continues one.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common.hpp"
#include "evogait/run/mpi_run.hpp"
#include "evogait/run/sweep.hpp"

namespace evogait::cli {
namespace {

// A grid value as JSON when it parses (25, 0.1, true), as the string otherwise.
nlohmann::json ValueJson(const std::string& text) {
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  return j.is_discarded() ? nlohmann::json(text) : j;
}

nlohmann::json SweepJson(const RunStore& store, int64_t sweep_id,
                         const std::vector<GridPoint>& points, const std::vector<int64_t>& ids) {
  nlohmann::json list = nlohmann::json::array();
  for (size_t i = 0; i < points.size(); ++i) {
    if (ids[i] == 0) continue;  // not begun (the sweep was interrupted before it)
    const RunRecord s = store.Load(ids[i]);
    nlohmann::json j = {{"run_id", ids[i]}};
    for (const auto& [k, v] : points[i].settings) j[k] = ValueJson(v);
    j["seed"] = s.seed;
    j["repeat"] = points[i].repeat;
    j["best_fitness"] = s.best_fitness;
    j["best_speed_mps"] = s.best_speed_mps;
    j["evaluations"] = s.evaluations;
    j["status"] = s.status;
    j["stop_reason"] = s.stop_reason;
    list.push_back(std::move(j));
  }
  return {{"sweep_id", sweep_id}, {"runs", list}};
}

}  // namespace

void AddSweep(CLI::App& app, int& status) {
  struct Options {
    ConfigOptions config;
    std::vector<std::string> grid;
    std::string name, resume;
    std::string db = kDefaultDbFile;
    int repeats = 1;
    bool json = false;
    MpiOptions mpi;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run a grid of settings with repeats, all recorded in the run database as one sweep (seed "
      "002's sweep over sigma0, lambda and mu). Every combination of the --grid values (the "
      "first --grid varying slowest) runs --repeats times; repeat r uses seed --seed + r. The "
      "runs go one after another, each using every worker (results do not depend on the "
      "count). A grid key without a dot is an optimizer setting: sigma0 (CMA-ES's initial step "
      "in the normalized box), lambda (offspring per generation, seed 002's lambda) and mu "
      "(parents in the weighted mean, seed 002's mu) for cmaes; with a dot it is any --set key "
      "(gait.KEY, fitness.KEY, episode.KEY). Every combination is checked before anything runs. "
      "An interrupted sweep continues with evogait sweep --resume ID: finished runs are kept, "
      "a run cut short resumes from its last generation (bit-identical), the rest run. Then: "
      "evogait table --sweep ID. With --mpi (mpirun -np N evogait sweep ... --mpi, or srun) "
      "the runs spread over the ranks, one run per rank at a time with --workers threads "
      "inside; rank 0 hands them out in order and writes the one database.");
  cmd->add_option("--grid", o->grid, "KEY=V1,V2,...: one axis of the grid (repeatable)");
  cmd->add_option("--repeats", o->repeats, "Runs per combination, seeds --seed, --seed + 1, ...")
      ->capture_default_str();
  cmd->add_option(
      "--resume", o->resume,
      "Continue sweep ID (only --db, --workers, --json and the --mpi options go with it)");
  cmd->add_option("--name", o->name, "The sweep's name (its runs are NAME plus their settings)");
  AddConfigOptions(*cmd, o->config, "Evaluations per run");
  AddDbOption(*cmd, o->db);
  cmd->add_flag("--json", o->json,
                "Print {\"sweep_id\", \"runs\": [{\"run_id\", the grid's settings, \"seed\", "
                "\"best_fitness\", ...}]} at the end; progress goes to stderr");
  AddMpiOptions(*cmd, o->mpi);
  cmd->footer(
      "Examples:\n"
      "  # three settings, three seeds each\n"
      "  evogait sweep --grid sigma0=0.05,0.1,0.3 --repeats 3 --budget 300\n"
      "  # finish sweep 1\n"
      "  evogait sweep --resume 1\n"
      "  # its runs on 4 MPI ranks\n"
      "  mpirun -np 5 --bind-to none evogait sweep --grid sigma0=0.05,0.1 --repeats 2 --mpi");
  cmd->callback([o, cmd, &status] {
    const std::unique_ptr<mpi::World> world = StartMpi(o->mpi);
    if (world && !world->root()) {
      // Rank 0 reports the job's status (see learn).
      ServeSweep(*world);
      status = 0;
      return;
    }
    if (world && o->mpi.no_work_on_root) {
      throw std::invalid_argument(
          "--mpi-no-work-on-root: a sweep's rank 0 only hands out runs and records them anyway");
    }
    if (world && world->size() < 2) {
      throw std::invalid_argument(
          "--mpi: a sweep needs at least 2 ranks (rank 0 hands the runs out and records them)");
    }
    auto given = [cmd](const char* name) { return cmd->count(name) > 0; };
    std::unique_ptr<RunStore> store;
    int64_t sweep_id = 0;
    SweepPlan plan;
    if (given("--resume")) {
      for (const char* other : {"--grid", "--repeats", "--name", "--robot", "--model", "--task",
                                "--gait", "--optimizer", "--fitness", "--budget", "--time-limit",
                                "--seed", "--set", "--config"}) {
        if (given(other)) {
          throw std::invalid_argument(fmt::format(
              "--resume takes only --db, --workers, --json and the --mpi options (the sweep "
              "keeps its settings), "
              "got {}",
              other));
        }
      }
      sweep_id = RunStore::ParseRunId(o->resume);
      store = std::make_unique<RunStore>(o->db, RunStore::Mode::kExisting);
      plan = SweepPlan::FromJson(store->Sweep(sweep_id).at("grid"));
      if (given("--workers")) plan.base.workers = o->config.given.workers;
    } else {
      plan.base = o->config.Build();
      plan.axes = ParseGrid(o->grid);
      plan.repeats = o->repeats;
    }
    CheckWorkers(plan.base.workers, "--workers");
    const std::vector<GridPoint> points = ExpandGrid(plan.base, plan.axes, plan.repeats);
    // Every combination is made before the first runs (and before the database is touched).
    CheckGrid(points);

    std::string name = o->name;
    if (!store) {
      store = std::make_unique<RunStore>(o->db, RunStore::Mode::kCreate);
      sweep_id = store->BeginSweep(plan.ToJson(), o->name);
      std::cerr << fmt::format("sweep {} in {}: {} runs\n", sweep_id, store->path(), points.size());
    } else {
      name = store->Sweep(sweep_id).at("name").get<std::string>();
      std::cerr << fmt::format("resuming sweep {} in {}: {} runs\n", sweep_id, store->path(),
                               points.size());
    }
    if (name.empty()) name = fmt::format("sweep{}", sweep_id);
    // Each run with the progress line and Ctrl-C of learn.
    const SweepLearner learn = [](const ResolvedRun& run, Recording& rec,
                                  const LearnCheckpoint* resume) {
      return LearnWithProgress(run, rec, resume);
    };
    auto say = [](const std::string& line) { std::cerr << line << "\n"; };
    const SweepOutcome done =
        world ? RunSweepMpi(*world, *store, sweep_id, points, name, o->mpi.timeout_s, say)
              : RunSweep(*store, sweep_id, points, name, learn, say);
    status = 0;
    if (done.interrupted) {
      std::cerr << fmt::format("interrupted: continue with evogait sweep --resume {} --db {}\n",
                               sweep_id, store->path());
      status = 130;
    } else {
      std::cerr << fmt::format("sweep {} done: evogait table --sweep {} --db {}\n", sweep_id,
                               sweep_id, store->path());
    }
    if (o->json) std::cout << SweepJson(*store, sweep_id, points, done.run_ids).dump(2) << "\n";
    if (world) world->Finish(status);
  });
}

}  // namespace evogait::cli
