#!/usr/bin/env python3
"""The Python module: the same numbers as the command line, errors as ValueError with the
command line's messages, the GIL released while genomes are scored, the examples running.

    PYTHONPATH=build/python python3 tests/python/module_test.py EVOGAIT_BINARY"""
import json
import math
import os
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import warnings

import numpy

import evogait

BIN = None
HERE = os.path.dirname(os.path.abspath(__file__))
TINY = {"episode.duration": 0.5, "episode.settle": 0.2}


class EvaluatorTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.ev = evogait.Evaluator(robot="quadruped", settings=TINY, workers=2, seed=3)

    def test_space_is_the_gaits_in_its_units(self):
        s = self.ev.space
        self.assertEqual(s.dim, len(s.names))
        self.assertEqual(len(s.lower), s.dim)
        self.assertTrue(all(lo <= x <= hi for lo, x, hi in zip(s.lower, s.initial, s.upper)))
        self.assertEqual((self.ev.robot, self.ev.gait, self.ev.seed), ("quadruped", "oscillator", 3))

    def test_scores_what_a_learn_run_recorded(self):
        with tempfile.TemporaryDirectory() as d:
            db = os.path.join(d, "run.db")
            cmd = [BIN, "learn", "--budget", "24", "--workers", "2", "--seed", "3",
                   "--set", "episode.duration=0.5", "--set", "episode.settle=0.2",
                   "--db", db, "--out", os.path.join(d, "out")]
            subprocess.run(cmd, check=True, capture_output=True)
            exported = os.path.join(d, "run.json")
            subprocess.run([BIN, "export", "1", "--db", db, "--format", "json", "-o", exported],
                           check=True, capture_output=True)
            with open(exported) as f:
                rows = [r for r in json.load(f)["individuals"] if r["generation"] == 2]
        rows.sort(key=lambda r: r["index"])
        self.assertGreaterEqual(len(rows), 4)
        genomes = [[r["genome"][n] for n in self.ev.space.names] for r in rows]
        recorded = [r["fitness"] for r in rows]
        # The generation in two batches, the second from first_index 2.
        got = list(self.ev.fitnesses(genomes[:2], generation=2))
        got += [e.fitness for e in self.ev.evaluate(genomes[2:], generation=2, first_index=2)]
        self.assertEqual(got, recorded)
        one = evogait.Evaluator(robot="quadruped", settings=TINY, workers=1, seed=3)
        self.assertEqual(list(one.fitnesses(genomes, generation=2)), recorded)

    def test_a_seed_per_call_is_an_evaluator_with_that_seed(self):
        robust = dict(TINY, **{"fitness.friction": [0.5, 1.5]})
        ev = evogait.Evaluator(settings=robust, fitness="robust", workers=1, seed=3)
        other = evogait.Evaluator(settings=robust, fitness="robust", workers=1, seed=4)
        g = [ev.space.initial]
        self.assertEqual(ev.fitnesses(g, seed=4)[0], other.fitnesses(g)[0])
        self.assertNotEqual(ev.fitnesses(g, seed=4)[0], ev.fitnesses(g)[0])
        self.assertEqual(ev.fitnesses(g, seed=3)[0], ev.fitnesses(g)[0])

    def test_none_is_the_robots_default(self):
        ev = evogait.Evaluator(robot="quadruped", gait=None, fitness=None, settings=None,
                               workers=1)
        self.assertEqual((ev.gait, ev.fitness), ("oscillator", "distance-stability"))

    def test_an_evaluation_carries_every_metric(self):
        e = self.ev.evaluate([self.ev.space.initial])[0]
        self.assertIsInstance(e.fitness, float)
        self.assertIn("mean_speed", e.metrics)
        self.assertIn("fell", e.flags)
        self.assertEqual(e.episodes, 1)
        self.assertIsInstance(self.ev.fitnesses(numpy.array([self.ev.space.initial])),
                              numpy.ndarray)

    def test_the_unit_box_maps_onto_the_bounds(self):
        s = self.ev.space
        unit = [(x - lo) / (hi - lo) for lo, x, hi in zip(s.lower, s.initial, s.upper)]
        back = [lo + u * (hi - lo) for lo, u, hi in zip(s.lower, unit, s.upper)]
        self.assertEqual(self.ev.fitnesses([unit], normalized=True)[0],
                         self.ev.fitnesses([back])[0])

    def test_out_of_bounds_values_are_projected_with_a_warning(self):
        s = self.ev.space
        far = list(s.initial)
        far[0] = s.upper[0] + 5
        edge = list(s.initial)
        edge[0] = s.upper[0]
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            f = self.ev.fitnesses([far, edge])
        self.assertEqual(f[0], f[1])
        self.assertEqual(len(caught), 1)
        self.assertIn("genomes[0][0] (%s) = " % s.names[0], str(caught[0].message))

    def test_bad_input_is_a_value_error_with_the_cli_message(self):
        dim = self.ev.space.dim
        with self.assertRaisesRegex(ValueError,
                                    r"^genomes\[0\] has 2 values, the search space has %d$" % dim):
            self.ev.evaluate([[1.0, 2.0]])
        nan = list(self.ev.space.initial)
        nan[1] = math.nan
        with self.assertRaisesRegex(ValueError, r"^genomes\[0\]\[1\] \(.*\) must be finite, got nan$"):
            self.ev.fitnesses([nan])
        with self.assertRaisesRegex(ValueError, r"did you mean 'episode.duration'\?$"):
            evogait.Evaluator(settings={"episode.duratoin": 1})
        with self.assertRaisesRegex(ValueError, r"^unknown robot 'quadrupd'"):
            evogait.Evaluator(robot="quadrupd")
        with self.assertRaisesRegex(ValueError, r"^workers must be >= 0, got -1$"):
            evogait.Evaluator(workers=-1)

    def test_the_gil_is_released_while_genomes_are_scored(self):
        ev = evogait.Evaluator(robot="quadruped", settings={"episode.duration": 3}, workers=1)
        done = threading.Event()
        worker = threading.Thread(
            target=lambda: (ev.fitnesses([ev.space.initial] * 4), done.set()))
        ticks = 0
        worker.start()
        while not done.is_set():
            ticks += 1
            time.sleep(0.001)
        worker.join()
        # Four 3 s episodes take a good fraction of a second: the main thread ran meanwhile.
        self.assertGreater(ticks, 20)


class LearnAndStoreTest(unittest.TestCase):
    def test_a_learn_run_from_python_is_the_command_lines(self):
        with tempfile.TemporaryDirectory() as d:
            db = os.path.join(d, "py.db")
            r = evogait.learn(robot="quadruped", budget=24, workers=2, seed=3, settings=TINY,
                              db=db)
            self.assertEqual((r["run_id"], r["db"]), (1, db))
            cli = subprocess.run(
                [BIN, "learn", "--budget", "24", "--workers", "1", "--seed", "3",
                 "--set", "episode.duration=0.5", "--set", "episode.settle=0.2",
                 "--db", os.path.join(d, "cli.db"), "--out", os.path.join(d, "out"), "--json"],
                check=True, capture_output=True, text=True)
            self.assertEqual(r["best_fitness"], json.loads(cli.stdout)["best_fitness"])
            store = evogait.Store(db)
            runs = store.runs()
            self.assertEqual([(x["id"], x["status"]) for x in runs], [(1, "finished")])
            individuals = store.individuals(1)
            self.assertEqual(len(individuals), runs[0]["evaluations"])
            self.assertEqual(max(i["fitness"] for i in individuals), r["best_fitness"])
            self.assertEqual(set(individuals[0]["genome"]), set(r["best_genome"]))
            self.assertEqual(len(store.generations(1)), runs[0]["generations"])
            try:
                import pandas  # noqa: F401 (optional)
                frame = store.frame(1)
                self.assertEqual(len(frame), len(individuals))
                self.assertIn("genome." + next(iter(r["best_genome"])), frame.columns)
            except ImportError:
                with self.assertRaisesRegex(ImportError, r"needs pandas"):
                    store.frame(1)
        self.assertIsNone(evogait.learn(budget=12, settings=TINY, workers=1, db=None)["run_id"])
        with self.assertRaisesRegex(ValueError, r"^budget must be >= 1, got 0$"):
            evogait.learn(budget=0, db=None)
        with self.assertRaisesRegex(ValueError, r"no such run database"):
            evogait.Store(os.path.join(tempfile.gettempdir(), "evogait-none", "x.db"))


class ExamplesTest(unittest.TestCase):
    def run_example(self, name, *args):
        out = subprocess.run([sys.executable, os.path.join(HERE, "..", "..", "examples",
                                                           "python", name), *args],
                             check=True, capture_output=True, text=True, env=os.environ)
        return json.loads(out.stdout)

    def test_deap_cmaes_drives_the_evaluator(self):
        r = self.run_example("deap_cmaes.py", "--budget", "36", "--workers", "2",
                             "--set", "episode.duration=0.5")
        self.assertEqual(r["evaluations"], 36)
        self.assertEqual(len(r["genome"]), evogait.Evaluator(settings=TINY).space.dim)

    def test_optuna_tpe_drives_the_evaluator(self):
        r = self.run_example("optuna_tpe.py", "--trials", "12", "--batch", "4", "--workers", "2")
        self.assertEqual(r["trials"], 12)
        self.assertGreater(r["best_fitness"], 0)


if __name__ == "__main__":
    BIN = sys.argv.pop(1)
    unittest.main(verbosity=1)
