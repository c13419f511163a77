#pragma once

// A resolved run over MPI ranks: rank 0 resolves it as always and sends every other rank the
// run as the store records it (its configuration and robot texts), so that nodes need no shared
// file system; each rank resolves it again and rank 0 checks that all of them rebuilt the same
// robot and task before any work.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "evogait/eval/mpi.hpp"
#include "evogait/run/resolve.hpp"
#include "evogait/run/sweep.hpp"
#include "evogait/store/store.hpp"

namespace evogait {

// What identifies a resolved run's task on a rank: a digest of the compiled MuJoCo model (what
// the robot files and this build's MuJoCo made of them) and of the resolved configuration.
std::string RunFingerprint(const ResolvedRun& run);

// Rank 0: sends `run` and the threads per rank (`workers`, 0: one per core of each node) to
// every rank and waits for each to have resolved it. Throws std::invalid_argument naming the
// first rank that could not (with its message) or that rebuilt a different robot or task.
void ShareRun(mpi::World& world, const ResolvedRun& run, int workers);

// Every rank but 0: receives the run rank 0 shares, resolves it, answers, and evaluates until
// rank 0 finishes the world; returns rank 0's exit status (a run this rank cannot resolve is
// told to rank 0, which refuses the run).
int ServeRun(mpi::World& world);

// A sweep over MPI ranks: its runs spread over the ranks, one run per rank at a time with the
// sweep's --workers threads inside. Rank 0 hands the points out in order as ranks ask for one,
// and writes every run into `store` (each a normal recorded run of the sweep, begun when it is
// handed out, so run ids follow the grid's order); it evaluates nothing itself. A rank that
// sends nothing for `timeout_s` while it holds a run (alive ranks report every second) is named
// and the job aborted. Returns as RunSweep does.
SweepOutcome RunSweepMpi(mpi::World& world, RunStore& store, int64_t sweep_id,
                         const std::vector<GridPoint>& points, const std::string& name,
                         double timeout_s, const std::function<void(const std::string&)>& say);

// Every rank but 0 of a sweep: learns the runs rank 0 hands out until there are none left;
// returns rank 0's exit status.
int ServeSweep(mpi::World& world);

}  // namespace evogait
