"""Tests of the Python module (ctest python.module): a plan from Python is the command line's plan
of the same file, errors are ValueError with the library's message, config dicts are checked.
Run as: python3 test_fcplan.py CLI SOURCE_DIR WORK_DIR [PIPE_PLAN_DIR]"""
import os
import shutil
import subprocess
import sys
import unittest

import numpy as np

import fcplan

CLI, SOURCE, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
PIPE_PLAN = sys.argv[4] if len(sys.argv) > 4 else ""
SHARED = os.environ.get("FCPLAN_SHARED", os.path.join(SOURCE, "..", "shared"))


def cylinder(n_around=48, n_up=30, radius=2.0, height=12.0):
    a = np.linspace(0.0, 2.0 * np.pi, n_around, endpoint=False)
    z = np.linspace(0.0, height, n_up)
    aa, zz = np.meshgrid(a, z)
    return np.column_stack([radius * np.cos(aa).ravel(), radius * np.sin(aa).ravel(), zz.ravel()])


def fresh(name):
    d = os.path.join(WORK, name)
    shutil.rmtree(d, ignore_errors=True)
    return d


def same_bytes(a, b):
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


class PlanEqualsTheCommandLine(unittest.TestCase):
    def check_same(self, cloud_file, config, cli_dir, py_dir):
        plan = fcplan.plan(fcplan.read_cloud(cloud_file), config, trajectory=False, evaluate=False)
        written = plan.write(py_dir, view=False)
        self.assertEqual(written, py_dir)
        for name in ("viewpoints.csv", "path.csv"):
            self.assertTrue(same_bytes(os.path.join(cli_dir, name), os.path.join(py_dir, name)), name)
        self.assertEqual(plan.viewpoints.shape[1], 6)
        self.assertEqual(plan.path.shape[1], 6)
        self.assertEqual(plan.report["counts"]["viewpoints"], len(plan.viewpoints))

    def test_synthetic_cloud(self):
        os.makedirs(WORK, exist_ok=True)
        cloud_file = os.path.join(WORK, "cylinder.xyz")
        np.savetxt(cloud_file, cylinder())
        cli_dir = fresh("cylinder-cli")
        # The command line without the sanitizer runtime preloaded for this interpreter (the test build's
        # binary carries its own).
        env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
        subprocess.run([CLI, "-q", "plan", cloud_file, "--no-trajectory", "--no-view", "--no-eval", "--out", cli_dir],
                       check=True, env=env)
        points = fcplan.read_cloud(cloud_file)
        self.assertEqual(points.dtype, np.float64)
        self.assertEqual(points.shape, (48 * 30, 3))
        self.check_same(cloud_file, None, cli_dir, fresh("cylinder-py"))

    def test_pipe_scene(self):
        cloud_file = os.path.join(SHARED, "scenes", "pipe.pcd")
        if not PIPE_PLAN or not os.path.exists(os.path.join(PIPE_PLAN, "viewpoints.csv")):
            if os.environ.get("CI") == "true":
                self.fail(f"{cloud_file} or its plan is missing (CI=true: CI always has the benchmark data)")
            line = f"{self.id()}: skipped, {cloud_file} is missing"
            if os.environ.get("FCPLAN_SKIP_LOG"):
                with open(os.environ["FCPLAN_SKIP_LOG"], "a") as log:
                    log.write(line + "\n")
            self.skipTest(line)
        self.check_same(cloud_file, os.path.join(SOURCE, "configs", "pipe.yaml"), PIPE_PLAN, fresh("pipe-py"))


class Errors(unittest.TestCase):
    def test_bad_input_is_a_value_error_with_the_library_message(self):
        with self.assertRaises(ValueError) as e:
            fcplan.plan(cylinder(), {"camera": {"hfov_deg": -5}})
        self.assertEqual(str(e.exception), "invalid configuration:\n  - camera.hfov_deg must be in (0, 180), got -5")
        with self.assertRaises(ValueError) as e:
            fcplan.plan(np.zeros((4, 2)))
        self.assertIn("expected an (N, 3) array", str(e.exception))
        with self.assertRaises(ValueError) as e:
            fcplan.read_cloud(os.path.join(WORK, "nothing-here.pcd"))
        self.assertIn("nothing-here.pcd", str(e.exception))

    def test_unknown_key_names_the_nearest(self):
        with self.assertRaises(ValueError) as e:
            fcplan.plan(cylinder(), {"camera": {"hfov": 60}})
        self.assertIn('did you mean "camera.hfov_deg"', str(e.exception))
        with self.assertRaises(ValueError) as e:
            fcplan.plan(cylinder(), {"viewpoints": {"greedy_tolerance": 0.1}})
        self.assertIn("viewpoints.advanced.greedy_tolerance", str(e.exception))


class Warnings(unittest.TestCase):
    def test_a_cloud_in_centimetres_is_refused_with_its_scale(self):
        with self.assertRaises(ValueError) as e:
            fcplan.plan(100.0 * cylinder())
        self.assertIn("--scale 0.01 makes it 4 x 4 x 12 m", str(e.exception))

    def test_a_plan_short_of_its_target_warns_why(self):
        # The ground at the cylinder's top: no viewpoint may be below it.
        config = {"scene": {"has_ground": True, "ground_z_m": 11.0, "start_m": [8.0, 0.0, 14.0]}}
        with self.assertWarns(UserWarning) as w:
            plan = fcplan.plan(cylinder(), config, trajectory=False, evaluate=False)
        self.assertIn("is below its target 99.5 %", str(w.warning))
        self.assertEqual(plan.report["coverage_shortfall"]["message"], str(w.warning))


class Evaluate(unittest.TestCase):
    def test_the_plans_own_figures(self):
        points = cylinder()
        plan = fcplan.plan(points, {"viewpoints": {"advanced": {"update_rounds": 2}}}, trajectory=False)
        m = fcplan.evaluate(points, plan.viewpoints[:, :5], config=plan.report["parameters"])
        self.assertAlmostEqual(m["viewpoint_coverage"], plan.report["metrics"]["viewpoint_coverage"], places=9)
        self.assertIsNone(m["trajectory_coverage"])
        self.assertIsNone(plan.photos)


class Sorties(unittest.TestCase):
    def test_a_budget_splits_the_plan_in_the_library_as_on_the_command_line(self):
        cloud_file = os.path.join(WORK, "cylinder-sorties.xyz")
        os.makedirs(WORK, exist_ok=True)
        np.savetxt(cloud_file, cylinder(height=30.0, n_up=60))
        config = {"scene": {"start_m": [10.0, 0.0, 0.0], "has_ground": False}, "trajectory": {"max_iterations": 30},
                  "mission": {"flight_budget_s": 100}}
        plan = fcplan.plan(fcplan.read_cloud(cloud_file), config, evaluate=False)
        s = plan.sorties
        self.assertGreaterEqual(len(s["sorties"]), 2)
        for so in s["sorties"]:  # the trajectory and the mission as exported both fit
            self.assertLessEqual(so["duration_s"], 100.0)
            self.assertLessEqual(so["mission_estimate_s"], 100.0)
        self.assertEqual(plan.trajectory.shape[0], 0)  # several sorties: no whole-plan trajectory
        self.assertEqual(plan.violations, [])
        py_dir = plan.write(fresh("sorties-py"), view=False)
        cli_dir = fresh("sorties-cli")
        env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
        subprocess.run([CLI, "-q", "plan", cloud_file, "--no-view", "--no-eval", "--out", cli_dir, "--set",
                        "scene.start_m=[10,0,0]", "--set", "scene.has_ground=false", "--set",
                        "trajectory.max_iterations=30", "--set", "mission.flight_budget_s=100"], check=True, env=env)
        for k in range(1, len(s["sorties"]) + 1):
            for name in ("path.csv", "trajectory.csv", "photos.csv"):
                rel = os.path.join("sorties", f"{k:02d}", name)
                self.assertTrue(same_bytes(os.path.join(cli_dir, rel), os.path.join(py_dir, rel)), rel)
        self.assertIsNone(fcplan.plan(cylinder(), trajectory=False, evaluate=False).sorties)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
