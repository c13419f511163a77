#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "evogait/eval/mpi.hpp"

namespace evogait::bench {

// `evogait bench mpi`: evaluations per second of one fixed batch (a CMA-ES population's worth
// of genomes around the robot's start, 5 s episodes) on threads and on MPI ranks, each layout
// its own mpirun, one thread pinned to each core for the baseline (a shared host's cores need
// not be equally fast); the parallel efficiency of 2 ranks x 1 thread, the bytes per evaluation
// and the share of an evaluation's time its messages cost; the same efficiency in learn.
struct MpiBenchOptions {
  std::string robot = "quadruped";
  int batch = 48;          // genomes per batch
  int repeats = 3;         // rounds of every layout (and of the learn comparison); medians
  int max_ranks = 3;       // layouts up to this many ranks (beyond the cores: oversubscribed)
  int learn_budget = 400;  // evaluations of the learn comparison (0: none)
  std::string program;     // this evogait (empty: /proc/self/exe)
};
void CheckOptions(const MpiBenchOptions& options);

nlohmann::json RunMpiBench(const MpiBenchOptions& options, std::ostream* progress);
void PrintMpiBench(const nlohmann::json& result, std::ostream& out);

// One layout's batch (the hidden `bench mpi-batch`), by every rank of an mpirun: rank 0 returns
// {"ranks", "threads", "evals_per_s", "s_per_eval", "bytes_per_eval", "message_s_per_eval"}
// (medians over the repeats), the others serve and return null. With no world: threads only.
nlohmann::json RunMpiBatch(mpi::World* world, const MpiBenchOptions& options, int threads,
                           bool work_on_root);

}  // namespace evogait::bench
