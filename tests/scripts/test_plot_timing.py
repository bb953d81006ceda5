#!/usr/bin/env python3
"""Tests of scripts/plot_timing.py on a synthetic run folder.

The folder is written by tests/timing/data/make_synthetic_run.py (timing_histograms.json,
loop_timing.csv, summary.json, meta.json as the bench's pump records them). Checked: every
histogram and time plot is written as a PNG (its magic bytes), listed on stdout, and the default
output directory is RUN/timing; sections with no samples are skipped with a note; a run folder
from before per-loop timing gets its time plot from timing.csv; malformed JSON, a wrong value, a
bad CSV row or a missing run folder end the script with exit status 2 and one error line naming
the file and the line or key, writing nothing.

Run: python3 tests/scripts/test_plot_timing.py   (stdlib unittest; the plotting cases need
python3-matplotlib and are skipped without it; the input-error cases always run).
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_test_support import assert_png, matplotlib_available  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(REPO, "scripts", "plot_timing.py")
MAKE_RUN = os.path.join(REPO, "tests", "timing", "data", "make_synthetic_run.py")
ALL_PLOTS = ["histogram_physics.png", "histogram_imu.png", "histogram_flight_controller.png",
             "histogram_closed_loop.png", "histogram_transit.png", "time_physics.png",
             "time_imu.png", "time_flight_controller.png", "time_closed_loop.png"]


HAVE_MATPLOTLIB = matplotlib_available()


def make_run(root):
    run = os.path.join(root, "20250101T000000Z-bench0")
    subprocess.run([sys.executable, MAKE_RUN, run], check=True, capture_output=True, timeout=120)
    return run


def run_script(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True,
                          timeout=300)


def edit_json(path, change):
    with open(path, encoding="utf-8") as f:
        data = json.load(f)
    change(data)
    with open(path, "w", encoding="utf-8") as f:
        json.dump(data, f, indent=1)


class PlotTimingTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.template_root = tempfile.mkdtemp()
        cls.template = make_run(cls.template_root)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.template_root, ignore_errors=True)

    def setUp(self):
        self.root = tempfile.mkdtemp()
        self.run_dir = os.path.join(self.root, os.path.basename(self.template))
        shutil.copytree(self.template, self.run_dir)
        self.out = os.path.join(self.root, "plots")

    def tearDown(self):
        shutil.rmtree(self.root, ignore_errors=True)

    def assert_png(self, path):
        assert_png(self, path)

    def assert_one_error(self, result, *parts):
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        lines = result.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, result.stderr)
        self.assertTrue(lines[0].startswith("plot_timing: error: "), lines[0])
        for part in parts:
            self.assertIn(part, lines[0])
        self.assertFalse(os.path.exists(self.out), "an invalid input still wrote plots")

    @unittest.skipUnless(HAVE_MATPLOTLIB, "matplotlib (python3-matplotlib) not installed")
    def test_writes_every_plot(self):
        result = run_script(self.run_dir, "--out", self.out)
        self.assertEqual(result.returncode, 0, result.stderr)
        for name in ALL_PLOTS:
            path = os.path.join(self.out, name)
            self.assert_png(path)
            self.assertIn(path, result.stdout.splitlines())
        self.assertEqual(result.stdout.strip().splitlines()[-1], f"plots: {self.out}")
        self.assertEqual(sorted(os.listdir(self.out)), sorted(ALL_PLOTS))

    @unittest.skipUnless(HAVE_MATPLOTLIB, "matplotlib (python3-matplotlib) not installed")
    def test_default_output_is_run_timing(self):
        result = run_script(self.run_dir)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assert_png(os.path.join(self.run_dir, "timing", "histogram_physics.png"))
        self.assertIn(f"plots: {os.path.join(self.run_dir, 'timing')}", result.stdout)

    @unittest.skipUnless(HAVE_MATPLOTLIB, "matplotlib (python3-matplotlib) not installed")
    def test_sections_without_samples_are_skipped(self):
        def change(d):
            d["closed_loop_latency"] = None
            d["closed_loop_note"] = "the flight controller sends no hilbench.debug.LatencyTag"
            d["transit"] = {}
            del d["loops"]["imu"]
            fc = d["loops"]["flight_controller"]["period_jitter"]
            fc.update({"count": 0, "bins": []})
        edit_json(os.path.join(self.run_dir, "timing_histograms.json"), change)
        result = run_script(self.run_dir, "--out", self.out)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assert_png(os.path.join(self.out, "histogram_physics.png"))
        for name in ("histogram_closed_loop.png", "histogram_imu.png", "histogram_transit.png",
                     "histogram_flight_controller.png"):
            self.assertFalse(os.path.exists(os.path.join(self.out, name)), name)
        self.assertIn("closed_loop: not measured: the flight controller sends no", result.stderr)
        self.assertIn("flight_controller: no samples", result.stderr)

    @unittest.skipUnless(HAVE_MATPLOTLIB, "matplotlib (python3-matplotlib) not installed")
    def test_run_folder_before_per_loop_timing(self):
        os.remove(os.path.join(self.run_dir, "timing_histograms.json"))
        os.remove(os.path.join(self.run_dir, "loop_timing.csv"))
        with open(os.path.join(self.run_dir, "timing.csv"), "w", encoding="utf-8") as f:
            f.write("wall_time_s,ticks,overruns,skipped_ticks,wake_p50_us,wake_p99_us,"
                    "wake_p999_us,wake_max_us,step_p50_us,step_p99_us,step_max_us\n")
            for k in range(5):
                f.write(f"{k + 1}.0,{1000 * (k + 1)},0,0,40,{100 + k},200,{300 + 50 * k},"
                        f"100,200,300\n")
        result = run_script(self.run_dir, "--out", self.out)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(os.listdir(self.out), ["time_physics.png"])
        self.assert_png(os.path.join(self.out, "time_physics.png"))
        self.assertIn("no histograms", result.stderr)

    def test_malformed_json_names_file_and_line(self):
        path = os.path.join(self.run_dir, "timing_histograms.json")
        edit_json(path, lambda d: None)  # one value per line
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
        lines[40] = lines[40] + " ]]"
        with open(path, "w", encoding="utf-8") as f:
            f.write("\n".join(lines) + "\n")
        result = run_script(self.run_dir, "--out", self.out)
        self.assert_one_error(result, f"{path}:41:", "invalid JSON")

    def test_wrong_value_names_file_and_key(self):
        path = os.path.join(self.run_dir, "timing_histograms.json")
        edit_json(path, lambda d: d["loops"]["physics"]["step_time"].update(p99_us="fast"))
        result = run_script(self.run_dir, "--out", self.out)
        self.assert_one_error(result, path, "loops.physics.step_time.p99_us", '"fast"')

        edit_json(path, lambda d: d["loops"]["physics"]["step_time"].update(
            p99_us=1.0, bins=[[5, 1], [3, 2]]))
        result = run_script(self.run_dir, "--out", self.out)
        self.assert_one_error(result, "loops.physics.step_time.bins[1]", "must ascend")

    def test_bad_csv_row_names_file_and_line(self):
        path = os.path.join(self.run_dir, "loop_timing.csv")
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
        fields = lines[6].split(",")
        fields[6] = "1x.5"  # p99_us of the 7th line
        lines[6] = ",".join(fields)
        with open(path, "w", encoding="utf-8") as f:
            f.write("\n".join(lines) + "\n")
        result = run_script(self.run_dir, "--out", self.out)
        self.assert_one_error(result, f"{path}:7:", "column p99_us", "'1x.5'")

    def test_missing_column_names_it(self):
        path = os.path.join(self.run_dir, "loop_timing.csv")
        with open(path, encoding="utf-8") as f:
            text = f.read()
        with open(path, "w", encoding="utf-8") as f:
            f.write(text.replace("p999_us,", "p999,", 1))
        result = run_script(self.run_dir, "--out", self.out)
        self.assert_one_error(result, f"{path}:1:", "'p999_us'")

    def test_missing_run_folder(self):
        result = run_script(os.path.join(self.root, "nope"), "--out", self.out)
        self.assert_one_error(result, "run folder not found", "nope")

    def test_not_a_run_folder(self):
        empty = os.path.join(self.root, "empty")
        os.makedirs(empty)
        result = run_script(empty, "--out", self.out)
        self.assert_one_error(result, "not a run folder")


if __name__ == "__main__":
    unittest.main()
