// `evogait learn`: a configuration (defaults, --config, options) resolved, learned, recorded,
// written out.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "common.hpp"
#include "evogait/report/video.hpp"
#include "evogait/run/from_run.hpp"
#include "evogait/run/mpi_run.hpp"

namespace evogait::cli {

void AddLearn(CLI::App& app, int& status) {
  struct Options {
    ConfigOptions config;
    RecordingOptions rec;
    MpiOptions mpi;
    std::string init_from;
    bool json = false;
    bool video = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "learn",
      "Evolve a gait for a robot in MuJoCo. With no options the quadruped learns to walk with "
      "its default gait, optimizer and fitness in about a minute. Every generation is recorded "
      "in the run database (--db, default evogait.db): a killed run continues with evogait "
      "resume RUN, bit-identical.");
  AddConfigOptions(*cmd, o->config, "Evaluations");
  AddRecordingOptions(*cmd, o->rec);
  AddMpiOptions(*cmd, o->mpi);
  cmd->add_option("--init-from", o->init_from,
                  "A recorded run (in --db) whose best individual this run starts from: CMA-ES's "
                  "mean, the GA's first individual; its robot and gait unless given");
  cmd->add_flag("--json", o->json,
                "Print one JSON object at the end (with \"run_id\"); progress goes to stderr");
  cmd->add_flag("--video", o->video,
                "Also render the best individual into best.mp4 in --out (needs ffmpeg and EGL)");
  cmd->footer(
      "Examples:\n"
      "  # the quadruped learns to walk, in about a minute\n"
      "  evogait learn\n"
      "  # seed 002's biped, another seed\n"
      "  evogait learn --robot darwin --budget 3000 --seed 2\n"
      "  # a model of your own; the rest is inferred\n"
      "  evogait learn --model go1.xml -o go1-out\n"
      "  # the evaluations over 4 MPI ranks\n"
      "  mpirun -np 4 --bind-to none evogait learn --mpi");
  cmd->callback([o, &status] {
    // Under MPI the other ranks only evaluate what rank 0 resolves and hands out.
    const std::unique_ptr<mpi::World> world = StartMpi(o->mpi);
    if (world && !world->root()) {
      // Rank 0 reports the job's status; an early non-zero exit here would make mpirun
      // kill rank 0 before it says why.
      ServeRun(*world);
      status = 0;
      return;
    }
    LearnConfig config = o->config.Build();
    CheckOutFolder(o->rec.out);
    std::unique_ptr<RunStore> store = OpenExistingStore(o->rec);
    if (!o->init_from.empty()) {
      const int64_t id = RunStore::ParseRunId(o->init_from);
      const RunStore source(o->rec.db, RunStore::Mode::kExisting);
      // The run's robot and gait unless this run names its own.
      const bool robot_given = o->config.Given("--robot") || o->config.Given("--model") ||
                               !o->config.config_file.empty();
      const IndividualRecord best = StartFromRun(config, source, id, !robot_given,
                                                 !o->config.Given("--gait") && config.gait.empty());
      std::cerr << fmt::format("starting from run {}'s best (individual {}, fitness {:.4f})\n", id,
                               best.id, best.fitness);
    }
    if (o->config.Given("--reference-from")) ApplyReferenceFrom(config, o->rec);
    // Refuse a video that cannot be made before learning, not after.
    if (o->video) CheckVideoAvailable();
    const ResolvedRun run = Resolve(config);
    // A bare model: what was inferred of it, once it loaded and before the learning starts
    // (every inference, line by line, is recorded in best.json).
    if (!config.model.empty()) {
      PrintRobotCheck(run.robot(), std::cerr);
      for (const std::string& line : run.inferred) {
        if (line.rfind("standing pose: found by stand", 0) == 0) std::cerr << line << "\n";
      }
    }
    Recording rec;
    rec.store = store.get();
    rec.create_db = o->rec.no_db ? "" : o->rec.db;
    rec.name = o->rec.name;
    const mpi::Settings mpi = o->mpi.Settings(config.workers);
    const RunRecord record = LearnWithProgress(run, rec, nullptr, world.get(), &mpi);
    status = FinishLearning(record, run, rec, o->rec.out, o->json, o->video);
    if (world) world->Finish(status);
  });
}

}  // namespace evogait::cli
