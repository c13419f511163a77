// `evogait bench mpi`, and the hidden `bench mpi-batch` it runs under mpirun for each layout.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "common.hpp"
#include "mpi_bench.hpp"

namespace evogait::cli {

void AddBenchMpi(CLI::App& bench, int& status) {
  auto options = std::make_shared<evogait::bench::MpiBenchOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "mpi",
      "Evaluations per second of one fixed batch (CMA-ES populations around the robot's start) "
      "on 1 and 2 threads and on 1, 2, ... MPI ranks of 1 thread (oversubscribed past the "
      "cores), each layout its own mpirun; the parallel efficiency of 2 ranks x 1 thread "
      "against 1, the bytes sent per evaluation, the share of an evaluation's time its messages "
      "cost (rank 0 idle, one remote thread, against that thread alone), and the same "
      "efficiency in the learning loop. Run it as a plain command: it starts mpirun itself.");
  cmd->add_option("--robot", options->robot, "Robot")->capture_default_str();
  cmd->add_option("--batch", options->batch, "Genomes per batch")->capture_default_str();
  cmd->add_option(
         "--repeats", options->repeats,
         "Rounds: each runs every layout once (the machine's speed drifts); medians are reported")
      ->capture_default_str();
  cmd->add_option("--max-ranks", options->max_ranks, "Layouts of 2 up to this many ranks")
      ->capture_default_str();
  cmd->add_option("--learn-budget", options->learn_budget,
                  "Evaluations of the learn comparison, 1 thread against 2 ranks (0: none)")
      ->capture_default_str();
  cmd->footer(
      "Examples:\n"
      "  # ranks against threads on this machine (it starts mpirun itself)\n"
      "  evogait bench mpi\n"
      "  # darwin, bigger batches, as JSON\n"
      "  evogait bench mpi --robot darwin --batch 96 --json");
  AddBenchRun(
      *cmd, status,
      [options] {
        evogait::bench::CheckOptions(*options);
        return evogait::bench::RunMpiBench(*options, &std::cerr);
      },
      evogait::bench::PrintMpiBench);

  struct Batch {
    evogait::bench::MpiBenchOptions bench;
    int threads = 1;
    MpiOptions mpi;
  };
  auto b = std::make_shared<Batch>();
  CLI::App* batch = bench.add_subcommand("mpi-batch", "One layout of bench mpi (under mpirun)");
  batch->group("");  // hidden: bench mpi runs it
  batch->add_option("--robot", b->bench.robot);
  batch->add_option("--batch", b->bench.batch);
  batch->add_option("--repeats", b->bench.repeats);
  batch->add_option("--threads", b->threads);
  AddMpiOptions(*batch, b->mpi);
  batch->callback([b, &status] {
    evogait::bench::CheckOptions(b->bench);
    const std::unique_ptr<mpi::World> world = StartMpi(b->mpi);
    const nlohmann::json j =
        evogait::bench::RunMpiBatch(world.get(), b->bench, b->threads, !b->mpi.no_work_on_root);
    if (!j.is_null()) std::cout << j.dump() << "\n";
    status = 0;
  });
}

}  // namespace evogait::cli
