#!/usr/bin/env python3
"""Optuna's TPE sampler tuning a gait through evogait's evaluator: one trial, one genome.

    PYTHONPATH=build/python python3 examples/python/optuna_tpe.py [--robot quadruped]
        [--trials 300] [--seed 1] [--batch 8]

Each round asks Optuna for `--batch` trials at once (ask/tell), scores them together on
evogait's threads, and tells Optuna their fitness; the first trial is the robot's designed gait
(enqueued), so the search starts where `evogait learn` does. Prints the best as JSON."""
import argparse
import json
import sys

import optuna

import evogait


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--robot", default="quadruped")
    p.add_argument("--trials", type=int, default=300)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--batch", type=int, default=8, help="trials scored together")
    p.add_argument("--workers", type=int, default=0)
    a = p.parse_args()

    ev = evogait.Evaluator(robot=a.robot, workers=a.workers, seed=a.seed)
    space = ev.space
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(direction="maximize",
                                sampler=optuna.samplers.TPESampler(seed=a.seed))
    study.enqueue_trial(dict(zip(space.names, space.initial)))
    done, generation = 0, 0
    while done < a.trials:
        generation += 1
        trials = [study.ask() for _ in range(min(a.batch, a.trials - done))]
        genomes = [[t.suggest_float(n, lo, hi) for n, lo, hi in
                    zip(space.names, space.lower, space.upper)] for t in trials]
        for t, r in zip(trials, ev.evaluate(genomes, generation=generation)):
            t.set_user_attr("mean_speed", r.metrics["mean_speed"])
            study.tell(t, r.fitness)
        done += len(trials)
        b = study.best_trial
        print(f"trials {done:4d}  best {b.value:.4f}  speed {b.user_attrs['mean_speed']:.3f} m/s",
              file=sys.stderr)
    b = study.best_trial
    print(json.dumps({"robot": ev.robot, "gait": ev.gait, "trials": done,
                      "best_fitness": b.value, "best_speed_mps": b.user_attrs["mean_speed"],
                      "genome": b.params}))


if __name__ == "__main__":
    main()
