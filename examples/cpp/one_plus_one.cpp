// A custom optimizer against evogait's evaluator: Rechenberg's (1+1)-ES with the 1/5 success
// rule, on the unit box of a robot's gait. evogait resolves the robot, the gait, the fitness
// and the episodes as `evogait learn` does; the search is this file's.
//   one_plus_one [ROBOT] [EVALUATIONS]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <evogait/eval/evaluator.hpp>
#include <evogait/run/config.hpp>
#include <evogait/run/resolve.hpp>
#include <exception>
#include <random>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  try {
    evogait::LearnConfig config;
    config.robot = argc > 1 ? argv[1] : "quadruped";
    const int budget = argc > 2 ? std::atoi(argv[2]) : 200;
    const evogait::ResolvedRun run = evogait::Resolve(config);
    const evogait::SearchSpace& space = run.setup.space;
    evogait::Evaluator evaluator(run.setup.task, /*workers=*/1, run.setup.seed);

    std::mt19937_64 rng(1);
    std::normal_distribution<double> normal;
    evogait::Genome parent = space.Normalize(space.Initial());
    double parent_fitness = evaluator.Evaluate({space.Denormalize(parent)}, 0).front().fitness;
    double sigma = 0.1;
    for (int k = 1; k < budget; ++k) {
      evogait::Genome child = parent;
      for (double& x : child) x = std::clamp(x + sigma * normal(rng), 0.0, 1.0);
      const evogait::Evaluation e = evaluator.Evaluate({space.Denormalize(child)}, k).front();
      const bool better = e.fitness > parent_fitness;
      if (better) {
        parent = child;
        parent_fitness = e.fitness;
      }
      sigma *= better ? std::exp(0.8) : std::exp(-0.2);  // the 1/5 rule: success 4x the failure
      sigma = std::clamp(sigma, 1e-4, 0.5);
    }
    std::printf(
        "{\"robot\": \"%s\", \"gait\": \"%s\", \"evaluations\": %d, \"best_fitness\": %.6f}\n",
        run.robot().name().c_str(), run.gait().c_str(), budget, parent_fitness);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "one_plus_one: %s\n", e.what());
    return 2;
  }
}
