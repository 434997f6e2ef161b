"""Tests of the hrp4_balance Python module (run by CTest with the system python3).

Oracles: the balance-region command line on the same inputs (its JSON output, which prints
every number in shortest round-trip form, so the values must match exactly), analytic regions
(a cube, a 3-4-5 triangle) for the queries, and SciPy's HiGHS LP for the Chebyshev centre of a
computed region.

Usage: test_hrp4_balance.py BALANCE_REGION_EXE SOURCE_DIR [unittest args]
"""
import copy
import json
import os
import subprocess
import sys
import threading
import unittest

import numpy as np

import hrp4_balance

EXE = None
DATA = None
INPUTS = None


def run_cli(*args):
    return subprocess.run([EXE, *args], capture_output=True, text=True, check=False)


def cli_region(*args):
    p = run_cli(*args)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def load(name):
    with open(os.path.join(DATA, name)) as f:
        return json.load(f)


class AgreesWithCommandLine(unittest.TestCase):
    CASES = [
        ("hrp4_two_feet.json", {}, []),
        ("hrp4_two_feet.json", {"static": True}, ["--static"]),
        ("hrp4_two_feet.json", {"method": "projection", "friction_sides": 4},
         ["--method", "projection", "--friction-sides", "4"]),
        ("hrp4_box_pushing.json", {}, []),
        ("hrp4_box_pushing.json", {"method": "projection", "tolerance": 1e-3},
         ["--method", "projection", "--tolerance", "1e-3"]),
    ]

    def check_same(self, region, cli):
        self.assertEqual(region.status, cli["status"])
        self.assertEqual(region.dimension, cli["dimension"])
        d = cli["dimension"]
        np.testing.assert_array_equal(region.vertices,
                                      np.array(cli["vertices"], dtype=float).reshape(-1, d))
        np.testing.assert_array_equal(region.halfspaces,
                                      np.array(cli["halfspaces"], dtype=float).reshape(-1, d + 1))
        self.assertEqual(region.faces, cli.get("faces", []))
        for key, value in cli["stats"].items():
            if key != "time_us":
                self.assertEqual(region.stats[key], value, key)

    def test_json_files_path_and_dict(self):
        for name, kwargs, flags in self.CASES:
            with self.subTest(name=name, flags=flags):
                path = os.path.join(DATA, name)
                cli = cli_region(path, *flags)
                self.check_same(hrp4_balance.compute_region(path, **kwargs), cli)
                self.check_same(hrp4_balance.compute_region(load(name), **kwargs), cli)

    def test_numpy_values_in_the_dict(self):
        stance = load("hrp4_two_feet.json")
        for c in stance["contacts"]:
            c["position"] = np.array(c["position"])
            c["friction"] = np.float64(c["friction"])
        path = os.path.join(DATA, "hrp4_two_feet.json")
        self.check_same(hrp4_balance.compute_region(stance), cli_region(path))
        stance["contacts"][0]["position"] = object()
        with self.assertRaisesRegex(TypeError, "contact_set: .* not a JSON value"):
            hrp4_balance.compute_region(stance)

    def test_stabiliplus_xml(self):
        path = os.path.join(INPUTS, "tripod.xml")
        for kwargs, flags in [({}, []), ({"static": True}, ["--static"])]:
            with self.subTest(flags=flags):
                self.check_same(hrp4_balance.compute_region(path, **kwargs), cli_region(path, *flags))

    def test_iteration_limit_is_a_status(self):
        path = os.path.join(DATA, "hrp4_box_pushing.json")
        flags = ["--method", "projection", "--max-iterations", "1", "--tolerance", "1e-9"]
        region = hrp4_balance.compute_region(path, method="projection", max_iterations=1,
                                             tolerance=1e-9)
        self.assertEqual(region.status, "iteration_limit")
        self.check_same(region, cli_region(path, *flags))


class BadInput(unittest.TestCase):
    def assert_value_error(self, pattern, *args, **kwargs):
        with self.assertRaisesRegex(ValueError, pattern):
            hrp4_balance.compute_region(*args, **kwargs)

    def cli_message(self, path, *flags):
        p = run_cli(path, *flags)
        self.assertEqual(p.returncode, 2)
        return p.stderr.strip().removeprefix("balance-region: ")

    def test_files_give_the_command_line_message(self):
        for name in ["missing_mass.json", "zero_normal.json", "fmin_gt_fmax.json",
                     "negative_friction.json", "forty_contacts.json", "nan_string.json",
                     "missing_position.xml", "not_a_contact_set.txt", "nonexistent.json"]:
            with self.subTest(name=name):
                path = os.path.join(INPUTS, name)
                with self.assertRaises(ValueError) as ctx:
                    hrp4_balance.compute_region(path)
                self.assertEqual(str(ctx.exception), self.cli_message(path))

    def test_dict_names_the_field(self):
        stance = load("hrp4_two_feet.json")
        bad = copy.deepcopy(stance)
        bad["contacts"][1]["normal"] = [0, 0, 0]
        self.assert_value_error(r"^contact_set: contacts\[1\]\.normal: zero vector", bad)
        bad = copy.deepcopy(stance)
        del bad["mass"]
        self.assert_value_error(r"^contact_set: missing field 'mass'", bad)
        bad = copy.deepcopy(stance)
        bad["contacts"][0]["fMax"] = 10
        self.assert_value_error(r"contacts\[0\].*fMax", bad)
        bad = copy.deepcopy(stance)
        bad["contacts"][0]["friction"] = float("nan")
        self.assert_value_error(r"friction", bad)

    def test_arguments(self):
        path = os.path.join(DATA, "hrp4_two_feet.json")
        self.assert_value_error(r"^method: 'simplex' is not one of", path, method="simplex")
        self.assert_value_error(r"^friction_sides: 2 outside \[3, 16\]", path, friction_sides=2)
        self.assert_value_error(r"^tolerance: must be a finite number > 0", path, tolerance=-1.0)
        self.assert_value_error(r"^max_iterations", path, max_iterations=0)
        self.assert_value_error(r"gravity: .* not along -z",
                                os.path.join(INPUTS, "tilted_gravity.json"), static=True)
        with self.assertRaises(TypeError):
            hrp4_balance.compute_region(42)


class NoEquilibrium(unittest.TestCase):
    def test_is_a_status_with_the_command_line_message(self):
        path = os.path.join(INPUTS, "no_equilibrium.json")
        for kwargs, flags in [({}, []), ({"static": True}, ["--static"])]:
            with self.subTest(flags=flags):
                region = hrp4_balance.compute_region(path, **kwargs)
                self.assertIn(region.status, ("empty", "no_interior"))
                self.assertFalse(region.ok)
                self.assertEqual(region.vertices.shape[0], 0)
                self.assertEqual(region.halfspaces.shape[0], 0)
                p = run_cli(path, *flags)
                self.assertEqual(p.returncode, 3)
                self.assertEqual(region.message, p.stderr.strip().removeprefix("balance-region: "))


class Queries(unittest.TestCase):
    def test_cube(self):
        # [0, 1]^3 with non-unit normals (scaled to unit by from_halfspaces).
        rows = np.array([[-2, 0, 0, 0], [3, 0, 0, 3], [0, -1, 0, 0], [0, 5, 0, 5],
                         [0, 0, -1, 0], [0, 0, 0.5, 0.5]], dtype=float)
        cube = hrp4_balance.Region.from_halfspaces(rows)
        self.assertEqual(cube.dimension, 3)
        self.assertAlmostEqual(cube.margin([0.5, 0.5, 0.5]), 0.5, places=15)
        self.assertAlmostEqual(cube.margin([0.1, 0.5, 0.7]), 0.1, places=15)
        self.assertAlmostEqual(cube.margin([1.5, 0.5, 0.5]), -0.5, places=15)
        self.assertTrue(cube.contains([0.5, 0.5, 0.5], margin=0.4))
        self.assertFalse(cube.contains([0.5, 0.5, 0.95], margin=0.1))
        centre, radius = cube.chebyshev_center()
        np.testing.assert_allclose(centre, [0.5, 0.5, 0.5], atol=1e-12)
        self.assertAlmostEqual(radius, 0.5, places=12)
        self.assertEqual(hrp4_balance.margin(cube, [0.5, 0.5, 0.25]), cube.margin([0.5, 0.5, 0.25]))

    def test_triangle_incircle(self):
        # Triangle (0, 0), (4, 0), (0, 3): incircle centre (1, 1), radius (3 + 4 - 5) / 2 = 1.
        rows = np.array([[-1, 0, 0], [0, -1, 0], [3, 4, 12]], dtype=float)
        tri = hrp4_balance.Region.from_halfspaces(rows)
        self.assertEqual(tri.dimension, 2)
        centre, radius = hrp4_balance.chebyshev_center(tri)
        np.testing.assert_allclose(centre, [1.0, 1.0], atol=1e-12)
        self.assertAlmostEqual(radius, 1.0, places=12)
        self.assertAlmostEqual(tri.margin([1.0, 1.0]), 1.0, places=12)

    def test_computed_region_against_numpy_and_scipy(self):
        region = hrp4_balance.compute_region(os.path.join(DATA, "hrp4_box_pushing.json"))
        a, b = region.halfspaces[:, :3], region.halfspaces[:, 3]
        np.testing.assert_allclose(np.linalg.norm(a, axis=1), 1.0, atol=1e-12)
        # Every vertex satisfies every half-space.
        self.assertLessEqual(float(np.max(region.vertices @ a.T - b)), 1e-9)
        rng = np.random.default_rng(7)
        lo, hi = region.vertices.min(axis=0), region.vertices.max(axis=0)
        for c in rng.uniform(lo - 0.05, hi + 0.05, size=(50, 3)):
            self.assertAlmostEqual(region.margin(c), float(np.min(b - a @ c)), places=12)
        centre, radius = region.chebyshev_center()
        try:
            from scipy.optimize import linprog
        except ImportError:
            self.skipTest("scipy not installed: no independent Chebyshev oracle")
        # max r s.t. a_k . c + r <= b_k (unit normals), r >= 0.
        res = linprog(c=[0, 0, 0, -1], A_ub=np.hstack([a, np.ones((len(b), 1))]), b_ub=b,
                      bounds=[(None, None)] * 3 + [(0, None)], method="highs")
        self.assertTrue(res.success)
        self.assertAlmostEqual(radius, res.x[3], places=9)
        self.assertAlmostEqual(region.margin(centre), radius, places=9)


class Threads(unittest.TestCase):
    def test_concurrent_calls_give_the_serial_result(self):
        path = os.path.join(DATA, "hrp4_box_pushing.json")
        serial = hrp4_balance.compute_region(path)
        results = [None] * 4

        def work(i):
            results[i] = hrp4_balance.compute_region(path)

        threads = [threading.Thread(target=work, args=(i,)) for i in range(len(results))]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        for r in results:
            np.testing.assert_array_equal(r.vertices, serial.vertices)
            np.testing.assert_array_equal(r.halfspaces, serial.halfspaces)


if __name__ == "__main__":
    EXE = sys.argv[1]
    DATA = os.path.join(sys.argv[2], "tests", "data")
    INPUTS = os.path.join(sys.argv[2], "tests", "cli", "inputs")
    unittest.main(argv=[sys.argv[0], *sys.argv[3:]], verbosity=2)
