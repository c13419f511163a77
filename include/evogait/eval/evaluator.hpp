#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "evogait/fitness/fitness.hpp"
#include "evogait/gait/gait.hpp"
#include "evogait/sim/episode.hpp"
#include "evogait/sim/robot.hpp"
#include "evogait/space/space.hpp"

namespace evogait {

// What is evaluated: a robot walking a gait, scored by a fitness, under episode settings.
// Genomes reaching the evaluator are in the gait's own units (Gait::Space()).
struct Task {
  std::shared_ptr<const Robot> robot;
  std::shared_ptr<const Gait> gait;
  std::shared_ptr<const Fitness> fitness;
  EpisodeSettings episode;
};

// One candidate assessed by the fitness function, however many episodes that took.
struct Evaluation {
  double fitness = 0;
  EvaluationFlags flags;
  // The episode the fitness came from (the worst one for Algorithm 1).
  Metrics metrics;
  int episodes = 0;
  // Live mode (live.hpp): the trial's falls, get-ups and effort; null otherwise. The run store
  // keeps it with the metrics, under "live".
  nlohmann::json live;
};
// As a learning loop's checkpoint keeps the best evaluation: the keys are the member names.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(Evaluation, fitness, flags, metrics, episodes, live)

// Evaluates generations on a pool of worker threads, each with its own Episode (one mjData)
// over the robot's one shared mjModel. Every evaluation's randomness derives from (seed,
// generation, index), so results do not depend on the number of workers.
class Evaluator {
 public:
  // workers = 0 means one per core. Throws std::invalid_argument for workers < 0.
  Evaluator(Task task, int workers, uint64_t seed);
  ~Evaluator();
  Evaluator(const Evaluator&) = delete;
  Evaluator& operator=(const Evaluator&) = delete;

  // genomes[k] is index first_index + k of its generation: a batch can be the middle of one.
  // A fitness that races (Fitness::race()) races within the batch.
  std::vector<Evaluation> Evaluate(const std::vector<Genome>& genomes, int64_t generation,
                                   int64_t first_index = 0);
  // One evaluation on the calling thread with worker `worker`'s Episode (replay, tests, and
  // the MPI layer's own threads): safe to call from several threads at once for distinct
  // workers, not beside Evaluate(). Throws std::invalid_argument for a worker out of range.
  Evaluation EvaluateOne(const Genome& genome, int64_t generation, int64_t index, int worker = 0);

  // Every worker's Episode::set_interrupt: Evaluate then throws EpisodeInterrupted once the
  // check answers true, whatever the episodes' length.
  void set_interrupt(const std::function<bool()>& interrupt);

  // A curriculum's stage (Fitness::curriculum()): the randomized ranges narrowed to `width`
  // (0..1) for the evaluations that follow; 1 (the full ranges) until set. Throws
  // std::invalid_argument outside [0, 1].
  void set_width(double width);
  double width() const { return width_; }

  int workers() const { return workers_; }
  int64_t episodes_run() const { return episodes_run_.load(); }
  const Task& task() const { return task_; }

 private:
  struct Pool;
  // Episodes [begin, end) of one evaluation, each with its own stream.
  std::vector<Metrics> Episodes(Episode& episode, const Genome& genome, int64_t generation,
                                int64_t index, int begin, int end) const;
  Evaluation Scored(std::vector<Metrics> runs) const;
  int EpisodeCount() const;  // of one evaluation now

  Task task_;
  int workers_;
  uint64_t seed_;
  double width_ = 1;
  std::atomic<int64_t> episodes_run_{0};
  std::unique_ptr<Pool> pool_;
};

}  // namespace evogait
