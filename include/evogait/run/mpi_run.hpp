#pragma once

// A resolved run over MPI ranks: rank 0 resolves it as always and sends every other rank the
// run as the store records it (its configuration and robot texts), so that nodes need no shared
// file system; each rank resolves it again and rank 0 checks that all of them rebuilt the same
// robot and task before any work.

#include <string>

#include "evogait/eval/mpi.hpp"
#include "evogait/run/resolve.hpp"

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

}  // namespace evogait
