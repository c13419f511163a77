#pragma once

// Evaluations over MPI ranks (OpenMPI, launched by mpirun or Slurm's srun). Rank 0 runs the
// optimizer and hands out genomes; every rank, rank 0 included unless told otherwise, evaluates
// them on its own pool of threads. Each evaluation's randomness derives from (seed, generation,
// index), so a run gives the same generations whatever the layout of ranks and threads.
//
// Waiting never spins: OpenMPI's blocking calls poll the network at full speed, which would
// take the core a rank's own workers need, so every wait here tests and sleeps.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "evogait/eval/evaluator.hpp"

namespace evogait::mpi {

// Whether this evogait was built with MPI.
bool Built();
// Whether this process was started by an MPI launcher (mpirun, srun): its environment says so.
bool Launched();

// How the ranks share the work.
struct Settings {
  int workers = 1;           // threads per rank (0: one per core)
  bool work_on_root = true;  // rank 0 evaluates too
  // A rank holding work that sends nothing for this long (alive ranks say so every second) is
  // taken as hung: rank 0 says so in one line and aborts the job.
  double timeout_s = 60;
};
// Throws std::invalid_argument naming the setting: workers < 0, timeout_s not > 0.
void CheckSettings(const Settings& settings);

// Thrown on a rank other than 0 that waits for rank 0 (World::Share) when rank 0 finishes the
// world instead (it refused its input): the rank exits with rank 0's status, saying nothing.
class Stopped : public std::runtime_error {
 public:
  explicit Stopped(int status) : std::runtime_error("stopped by rank 0"), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

// This process's place in the MPI world: MPI_Init_thread on construction, MPI_Finalize on
// destruction. One per process. Throws std::invalid_argument when evogait was built without
// MPI or the process was not started by an MPI launcher.
class World {
 public:
  explicit World(const std::string& what = "--mpi");
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }

  // Rank 0's `bytes` on every rank (what rank 0 passes; the others' argument is ignored).
  std::string Share(const std::string& bytes);
  // Every rank's `bytes` on rank 0, by rank; empty elsewhere.
  std::vector<std::string> Gather(const std::string& bytes);
  // Rank 0: tells every other rank to exit with `status`, waits for each to acknowledge
  // (discarding whatever they still send) and returns. Other ranks: waits for that word and
  // returns the status. Called at most once; the destructor of a root World calls it with 2
  // when nothing did (an exception on rank 0 leaves no rank waiting).
  int Finish(int status = 0);
  // Messages of the layers above (the sweep's scheduler), tags from kUserTag up.
  static constexpr int kUserTag = 100;
  struct Message {
    int source = 0, tag = 0;
    std::string bytes;
  };
  // Sends `bytes` to rank `dest` under `tag` (>= kUserTag), without spinning while it waits.
  void Post(int dest, int tag, const std::string& bytes);
  // The next message under a tag >= kUserTag from `source` (-1: any rank), waiting up to
  // `wait_s` without spinning; none when nothing came. On a rank other than 0, rank 0 finishing
  // the world meanwhile throws Stopped (acknowledged).
  std::optional<Message> Next(int source, double wait_s);

  // Ends the whole job at once (MPI_Abort), after `message` on standard error.
  [[noreturn]] void Abort(const std::string& message, int status = 1);

  // Bytes rank 0 sent and received for evaluations (the Evaluator's messages).
  int64_t bytes_sent() const { return bytes_sent_; }
  int64_t bytes_received() const { return bytes_received_; }
  // Seconds every rank spent packing, sending, receiving and unpacking evaluation messages (as
  // the other ranks last reported theirs): what the distribution costs beside the simulation.
  double message_s() const {
    double s = message_s_;
    for (double r : remote_message_s_) s += r;
    return s;
  }

 private:
  friend class Evaluator;
  friend int Serve(World& world, const Task& task, uint64_t seed, const Settings& settings);
  int rank_ = 0, size_ = 1;
  bool finished_ = false;
  int64_t bytes_sent_ = 0, bytes_received_ = 0;
  double message_s_ = 0;
  std::vector<double> remote_message_s_;
};

// Rank 0's evaluator: generations spread over every rank. Genomes go out at most two per
// message as ranks ask for them (episodes differ widely in length: a fall ends one early), and
// each evaluation comes back whole (fitness, flags, metrics).
class Evaluator {
 public:
  // `seed` is the run's. Throws std::invalid_argument for bad settings, when called on a rank
  // other than 0, or when no rank would work (one rank and !work_on_root).
  Evaluator(World& world, Task task, uint64_t seed, const Settings& settings);
  ~Evaluator();
  Evaluator(const Evaluator&) = delete;
  Evaluator& operator=(const Evaluator&) = delete;

  // As evogait::Evaluator::Evaluate, the same results bit for bit. Throws EpisodeInterrupted
  // when the interrupt check answers true, std::runtime_error for an evaluation that failed on
  // another rank (naming it); calls World::Abort for a rank that hangs.
  std::vector<Evaluation> Evaluate(const std::vector<Genome>& genomes, int64_t generation,
                                   int64_t first_index = 0);
  void set_interrupt(const std::function<bool()>& interrupt);

  // Threads evaluating, over every rank.
  int total_workers() const { return total_workers_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int total_workers_ = 0;
};

// Every rank but 0: evaluates what rank 0 hands out, on `settings.workers` threads, until rank
// 0 finishes the world; returns the status rank 0 finished it with.
int Serve(World& world, const Task& task, uint64_t seed, const Settings& settings);

}  // namespace evogait::mpi
