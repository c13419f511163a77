#!/usr/bin/env python3
"""The Python module's cost: what a Python caller pays per evaluation beyond the simulation,
and the speed-up of two worker threads over one, on the quadruped's 5 s episodes.

    PYTHONPATH=build/python python3 bench/python_bench.py [--batch 48] [--repeats 5]

Overhead: the time per evaluation of an episode of one control step (0.02 s: no simulation to
speak of, everything else, the genome's conversion in and the metrics' conversion out
included) over that of a 5 s episode: an upper bound of the binding's share. Speed-up: a batch
on 1 and on 2 threads. Medians of --repeats; one JSON object on stdout."""
import argparse
import json
import statistics
import time

import evogait


def timed(ev, genomes, repeats):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        ev.evaluate(genomes)
        times.append(time.perf_counter() - t)
    return statistics.median(times) / len(genomes)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--batch", type=int, default=48)
    p.add_argument("--repeats", type=int, default=5)
    a = p.parse_args()
    five = {"episode.duration": 5}
    ev1 = evogait.Evaluator(robot="quadruped", settings=five, workers=1)
    genomes = [ev1.space.initial] * a.batch
    per_eval_1 = timed(ev1, genomes, a.repeats)
    ev2 = evogait.Evaluator(robot="quadruped", settings=five, workers=2)
    per_eval_2 = timed(ev2, genomes, a.repeats)
    tiny = evogait.Evaluator(robot="quadruped", settings={"episode.duration": 0.02,
                                                          "episode.settle": 0}, workers=1)
    per_eval_tiny = timed(tiny, [tiny.space.initial] * (a.batch * 20), a.repeats)
    print(json.dumps({"batch": a.batch, "repeats": a.repeats,
                      "s_per_eval_1_thread": per_eval_1, "s_per_eval_2_threads": per_eval_2,
                      "speedup_2_threads": per_eval_1 / per_eval_2,
                      "s_per_eval_one_step_episode": per_eval_tiny,
                      "overhead_share_upper_bound": per_eval_tiny / per_eval_1}))


if __name__ == "__main__":
    main()
