// `evogait resume RUN`: continues a killed or interrupted run from its last complete
// generation, bit-identical to the run never interrupted.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "common.hpp"
#include "evogait/run/mpi_run.hpp"

namespace evogait::cli {

void AddResume(CLI::App& app, int& status) {
  struct Options {
    std::string run, db = kDefaultDbFile, out = "evogait-out";
    int workers = 0;
    bool json = false;
    MpiOptions mpi;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "resume",
      "Continue a recorded run that was killed or interrupted from its last complete "
      "generation. The result is bit-identical to the run never interrupted (same genomes, "
      "fitness and best; wall time aside, so a --time-limit stop is not reproducible). The "
      "robot comes from the model and robot.toml recorded when the run began.");
  cmd->add_option("RUN", o->run, "Run id (see evogait runs)")->required();
  AddDbOption(*cmd, o->db);
  cmd->add_option("--workers", o->workers,
                  "Worker threads (default: as the run was started; results do not depend on "
                  "it)");
  cmd->add_option("-o,--out", o->out, "Output folder")->capture_default_str();
  cmd->add_flag("--json", o->json, "Print the same JSON object as evogait learn --json at the end");
  AddMpiOptions(*cmd, o->mpi);
  cmd->footer(
      "Examples:\n"
      "  # continue run 3 where it stopped\n"
      "  evogait resume 3\n"
      "  # on 4 threads, the summary as JSON\n"
      "  evogait resume 3 --workers 4 --json\n"
      "  # the rest of it over MPI\n"
      "  mpirun -np 4 --bind-to none evogait resume 3 --mpi");
  cmd->callback([o, cmd, &status] {
    const std::unique_ptr<mpi::World> world = StartMpi(o->mpi);
    if (world && !world->root()) {
      // Rank 0 reports the job's status; an early non-zero exit here would make mpirun
      // kill rank 0 before it says why.
      ServeRun(*world);
      status = 0;
      return;
    }
    const int64_t id = RunStore::ParseRunId(o->run);
    RunStore store(o->db, RunStore::Mode::kExisting);
    const RunRecord recorded = store.Load(id);
    // A run killed between its last generation and its summary is finished but has no summary
    // yet: resuming it runs no generation and writes the summary.
    if (recorded.status == "finished" && !recorded.summary.is_null()) {
      std::cerr << fmt::format("run {} already finished ({}); nothing to resume\n", id,
                               recorded.stop_reason);
      if (o->json) std::cout << recorded.summary.dump(2) << "\n";
      status = 0;
      if (world) world->Finish(status);
      return;
    }
    LearnConfig config = LearnConfig::FromJson(recorded.config);
    if (cmd->count("--workers") > 0) {
      CheckWorkers(o->workers, "--workers");
      config.workers = o->workers;
    }
    CheckOutFolder(o->out);
    const ResolvedRun run =
        Resolve(config, RobotFromTexts(recorded.robot, recorded.model_text, recorded.toml_text));
    const LearnCheckpoint checkpoint = CheckpointOf(store, id);
    std::cerr << fmt::format("resuming run {} after generation {} ({} evaluations)\n", id,
                             checkpoint.generation, checkpoint.loop.evaluations);
    Recording rec;
    rec.store = &store;
    rec.run_id = id;
    const mpi::Settings mpi = o->mpi.Settings(config.workers);
    const RunRecord record = LearnWithProgress(run, rec, &checkpoint, world.get(), &mpi);
    status = FinishLearning(record, run, rec, o->out, o->json);
    if (world) world->Finish(status);
  });
}

}  // namespace evogait::cli
