// The learning loop: optimizer -> genomes -> evaluator -> fitness -> tell.
#include "evogait/eval/learn.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <stdexcept>

#include "evogait/core/stats.hpp"
#include "evogait/optim/registry.hpp"

namespace evogait {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

double EstimatedSecondsLeft(const GenerationStats& g, const LearnSetup& setup) {
  double left = g.evaluations_per_s > 0
                    ? std::max<double>(0, setup.budget - g.evaluations) / g.evaluations_per_s
                    : 0;
  // A live run is mostly stopped by its simulated time, which the evaluation rate says nothing
  // about.
  const LiveSettings& live = setup.live;
  if (live.enabled && live.sim_time > 0 && g.sim_s > 0 && g.wall_s > 0) {
    const double by_sim = std::max(0.0, live.sim_time - g.sim_s) / (g.sim_s / g.wall_s);
    left = left > 0 ? std::min(left, by_sim) : by_sim;
  }
  if (setup.time_limit > 0) left = std::min(left, std::max(0.0, setup.time_limit - g.wall_s));
  return left;
}

LearnResult Learn(const LearnSetup& setup, const LearnHooks& hooks) {
  const Clock::time_point start = Clock::now();
  const LearnCheckpoint* resume = hooks.resume;
  const SearchSpace& space = setup.space;
  // Optimizers search the unit box, so that sigma0 and mutation widths mean the same on every
  // gait.
  std::unique_ptr<Optimizer> optimizer =
      MakeOptimizer(setup.optimizer, space.Normalized(), setup.seed, setup.optimizer_settings);
  // A live run has one robot: no worker pool, the candidates walk one after another.
  std::unique_ptr<LiveSession> live;
  std::unique_ptr<Evaluator> evaluator;
  if (setup.live.enabled) {
    if (hooks.evaluate) throw std::invalid_argument("a live run evaluates on its one robot");
    live = std::make_unique<LiveSession>(setup.task, setup.live);
  } else if (!hooks.evaluate) {
    evaluator = std::make_unique<Evaluator>(setup.task, setup.workers, setup.seed);
  }
  // A stop request also ends the episodes under way: the generation they belong to is
  // abandoned, so the run ends at its last complete generation, where a resume continues.
  if (hooks.interrupted) {
    if (live) live->set_interrupt(hooks.interrupted);
    if (evaluator) evaluator->set_interrupt(hooks.interrupted);
  }

  LearnResult result;
  LearnLoopState loop;
  if (resume && resume->generation > 0) {
    optimizer->Restore(resume->optimizer_state);
    loop = resume->loop;
    result.log = resume->log;
    if (live) {
      if (loop.live.is_null()) {
        throw std::invalid_argument("resume: the live run's checkpoint holds no simulation state");
      }
      live->Restore(loop.live);
    }
  }
  // Wall time accumulates over the processes that worked on the run.
  const double wall_before = loop.wall_s;
  auto elapsed = [&] {
    return wall_before + std::chrono::duration<double>(Clock::now() - start).count();
  };
  auto stop_reasons = [&](double wall_s) {
    std::vector<std::string> stop = optimizer->Stop();
    if (loop.evaluations >= setup.budget) stop.push_back("Budget");
    if (setup.time_limit > 0 && wall_s >= setup.time_limit) stop.push_back("TimeLimit");
    if (live && setup.live.sim_time > 0 && live->counters().sim_time_s >= setup.live.sim_time) {
      stop.push_back("SimTime");
    }
    return stop;
  };

  // A run resumed after its last generation was recorded but before it was marked finished
  // stops here instead of running one generation more than the run never interrupted.
  std::vector<std::string> stop;
  if (resume && resume->generation > 0) stop = stop_reasons(loop.wall_s);
  // A curriculum widens the ranges with the best generation median so far (Curriculum).
  const double full_at = setup.task.fitness->curriculum().full_at;
  if (full_at > 0 && !evaluator) {
    throw std::invalid_argument(
        "fitness.curriculum widens the ranges generation by generation on this process's "
        "threads: not with a live run or --mpi");
  }
  auto width = [&] { return std::clamp(loop.curriculum_median / full_at, 0.0, 1.0); };
  while (stop.empty()) {
    const double width_used = full_at > 0 ? width() : 1.0;
    if (full_at > 0) evaluator->set_width(width_used);
    const std::vector<Genome> asked = optimizer->Ask();
    std::vector<Genome> genomes;
    genomes.reserve(asked.size());
    for (const Genome& g : asked) genomes.push_back(space.Denormalize(g));
    std::vector<Evaluation> evals;
    try {
      evals = live        ? live->Evaluate(genomes)
              : evaluator ? evaluator->Evaluate(genomes, optimizer->generation())
                          : hooks.evaluate(genomes, optimizer->generation());
    } catch (const EpisodeInterrupted&) {
      stop.push_back("Interrupted");
      break;
    }
    std::vector<double> fitness;
    fitness.reserve(evals.size());
    for (size_t i = 0; i < evals.size(); ++i) {
      fitness.push_back(evals[i].fitness);
      loop.episodes += evals[i].episodes;
      if (evals[i].flags.unstable) ++loop.unstable;
      if (!loop.have_best || evals[i].fitness > loop.best.fitness) {
        loop.have_best = true;
        loop.best = evals[i];
        loop.best_genome = genomes[i];
      }
    }
    if (full_at > 0) loop.curriculum_median = std::max(loop.curriculum_median, Median(fitness));
    optimizer->Tell(asked, fitness);
    loop.evaluations = optimizer->evaluations();
    loop.wall_s = elapsed();
    if (live) loop.live = live->State();

    GenerationStats g;
    g.generation = optimizer->generation();
    g.evaluations = loop.evaluations;
    g.best_fitness = loop.best.fitness;
    g.best_speed_mps = loop.best.metrics.mean_speed;
    g.generation_best = *std::max_element(fitness.begin(), fitness.end());
    g.generation_mean = Mean(fitness);
    g.generation_sd = SampleSd(fitness);
    g.wall_s = loop.wall_s;
    // The rate of this process alone: a resumed run's earlier wall time is not its speed.
    const double own_s = loop.wall_s - wall_before;
    const int64_t own_evals = loop.evaluations - (resume ? resume->loop.evaluations : 0);
    g.evaluations_per_s = own_s > 0 ? own_evals / own_s : 0;
    if (live) g.sim_s = live->counters().sim_time_s;
    g.stats = optimizer->stats();
    if (full_at > 0) g.stats["curriculum_width"] = width_used;
    result.log.push_back(g);
    if (hooks.progress) hooks.progress(g);

    stop = stop_reasons(g.wall_s);
    if (hooks.record) {
      const nlohmann::json state = optimizer->State();
      hooks.record(GenerationRecord{g, asked, genomes, evals, state, loop, stop});
    }
    if (stop.empty() && hooks.interrupted && hooks.interrupted()) stop.push_back("Interrupted");
  }
  result.stop_reasons = stop;
  result.best = loop.best;
  result.best_genome = loop.best_genome;
  result.evaluations = loop.evaluations;
  result.episodes = loop.episodes;
  result.unstable = loop.unstable;
  result.wall_s = elapsed();
  if (live) result.live = live->Report();
  return result;
}

}  // namespace evogait
