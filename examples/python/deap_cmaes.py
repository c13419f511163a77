#!/usr/bin/env python3
"""DEAP's CMA-ES (Hansen's strategy, deap.cma.Strategy) evolving a gait through evogait's
evaluator: the optimizer is DEAP's, the robot, the gait and the fitness are evogait's.

    PYTHONPATH=build/python python3 examples/python/deap_cmaes.py [--robot quadruped]
        [--budget 1800] [--sigma 0.1] [--seed 1] [--workers 0]

Searches the unit box (normalized=True), as `evogait learn` hands its optimizers the gait's
parameters, from the robot's designed gait; prints one line per generation on stderr and the
best at the end as JSON on stdout."""
import argparse
import json
import random
import sys

import numpy
from deap import base, cma, creator

import evogait


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--robot", default="quadruped")
    p.add_argument("--budget", type=int, default=1800, help="evaluations")
    p.add_argument("--sigma", type=float, default=0.1, help="initial step, in box units")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--workers", type=int, default=0, help="threads (0: one per core)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="an evogait setting, e.g. episode.duration=5")
    a = p.parse_args()
    settings = {}
    for s in a.set:
        key, _, value = s.partition("=")
        try:
            settings[key] = json.loads(value)
        except json.JSONDecodeError:
            settings[key] = value

    ev = evogait.Evaluator(robot=a.robot, settings=settings, workers=a.workers, seed=a.seed)
    space = ev.space
    lower, upper = numpy.array(space.lower), numpy.array(space.upper)
    start = (numpy.array(space.initial) - lower) / (upper - lower)

    random.seed(a.seed)
    numpy.random.seed(a.seed)  # deap.cma.Strategy samples with numpy's global generator
    creator.create("FitnessMax", base.Fitness, weights=(1.0,))
    creator.create("Individual", list, fitness=creator.FitnessMax)
    strategy = cma.Strategy(centroid=list(start), sigma=a.sigma)
    toolbox = base.Toolbox()
    toolbox.register("generate", strategy.generate, creator.Individual)
    toolbox.register("update", strategy.update)

    best, best_eval, used, generation = None, None, 0, 0
    while used < a.budget:
        generation += 1
        population = toolbox.generate()
        # CMA-ES samples outside the box; the evaluator projects onto it (and warns), and
        # DEAP's update sees the points it sampled.
        clipped = [list(numpy.clip(ind, 0.0, 1.0)) for ind in population]
        results = ev.evaluate(clipped, generation=generation, normalized=True)
        for ind, r in zip(population, results):
            ind.fitness.values = (r.fitness,)
            if best_eval is None or r.fitness > best_eval.fitness:
                best, best_eval = list(numpy.clip(ind, 0.0, 1.0)), r
        toolbox.update(population)
        used += len(population)
        print(f"gen {generation:4d}  evals {used:5d}  best {best_eval.fitness:.4f}  "
              f"speed {best_eval.metrics['mean_speed']:.3f} m/s", file=sys.stderr)

    genome = list(lower + numpy.array(best) * (upper - lower))
    print(json.dumps({"robot": ev.robot, "gait": ev.gait, "fitness_name": ev.fitness,
                      "evaluations": used, "best_fitness": best_eval.fitness,
                      "best_speed_mps": best_eval.metrics["mean_speed"],
                      "fell": best_eval.metrics["fell"],
                      "genome": dict(zip(space.names, genome))}))


if __name__ == "__main__":
    main()
