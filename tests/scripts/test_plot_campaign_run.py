#!/usr/bin/env python3
"""Tests of scripts/plot_campaign_run.py on a synthetic run folder.

The telemetry.csv is written here: a 5 degree pitch step tracked with a first-order lag, six
rotor commands, a failsafe flag and an unused extra column. Checked: attitude.png, error.png and
rotors.png are written as PNGs into the run folder and listed on stdout; without cmd_<n>
columns there is no rotors.png; a missing column, a bad number, a missing telemetry.csv or a
missing folder end the script with exit status 2 and one error line naming the file and the
column or line, writing nothing.

Run: python3 tests/scripts/test_plot_campaign_run.py   (stdlib unittest; the plotting cases
need python3-matplotlib and are skipped without it; the input-error cases always run).
"""

import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_test_support import assert_png, matplotlib_available  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(REPO, "scripts", "plot_campaign_run.py")
HAVE_MATPLOTLIB = matplotlib_available()
BASE_COLUMNS = ["t_s", "pitch_deg", "roll_deg", "yaw_deg", "ref_pitch_deg", "ref_roll_deg",
                "ref_yaw_deg", "altitude_m"]


def write_telemetry(run_dir, rotors=True, extra=True):
    columns = list(BASE_COLUMNS)
    if rotors:
        columns += [f"cmd_{i}" for i in range(1, 7)]
    if extra:
        columns += ["failsafe", "battery_v"]
    os.makedirs(run_dir, exist_ok=True)
    with open(os.path.join(run_dir, "telemetry.csv"), "w", encoding="utf-8") as f:
        f.write(",".join(columns) + "\n")
        for k in range(400):
            t = 0.01 * k
            ref = 5.0 if t >= 1.0 else 0.0
            pitch = ref * (1.0 - math.exp(-(t - 1.0) / 0.2)) if t >= 1.0 else 0.0
            row = [t, pitch, 0.01 * math.sin(t), 0.0, ref, 0.0, 0.0, min(2.0, t)]
            if rotors:
                row += [0.5 + 0.01 * i * math.sin(t) for i in range(6)]
            if extra:
                row += [1 if 2.5 <= t < 3.0 else 0, 16.0]
            f.write(",".join(f"{v:g}" for v in row) + "\n")


def run_script(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True,
                          timeout=300)


class PlotCampaignRunTest(unittest.TestCase):
    def setUp(self):
        self.root = tempfile.mkdtemp()
        self.run_dir = os.path.join(self.root, "sweep_0")

    def tearDown(self):
        shutil.rmtree(self.root, ignore_errors=True)

    def pngs(self):
        return sorted(n for n in os.listdir(self.run_dir) if n.endswith(".png"))

    def assert_png(self, path):
        assert_png(self, path)

    def assert_one_error(self, result, *parts):
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        lines = result.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, result.stderr)
        self.assertTrue(lines[0].startswith("plot_campaign_run: error: "), lines[0])
        for part in parts:
            self.assertIn(part, lines[0])
        if os.path.isdir(self.run_dir):
            self.assertEqual(self.pngs(), [], "an invalid input still wrote plots")

    @unittest.skipUnless(HAVE_MATPLOTLIB, "matplotlib (python3-matplotlib) not installed")
    def test_writes_every_plot(self):
        write_telemetry(self.run_dir)
        result = run_script(self.run_dir)
        self.assertEqual(result.returncode, 0, result.stderr)
        names = ["attitude.png", "error.png", "rotors.png"]
        for name in names:
            path = os.path.join(self.run_dir, name)
            self.assert_png(path)
            self.assertIn(path, result.stdout.splitlines())
        self.assertEqual(self.pngs(), names)
        self.assertEqual(result.stdout.strip().splitlines()[-1], f"plots: {self.run_dir}")

    @unittest.skipUnless(HAVE_MATPLOTLIB, "matplotlib (python3-matplotlib) not installed")
    def test_no_rotor_columns_no_rotor_plot(self):
        write_telemetry(self.run_dir, rotors=False, extra=False)
        result = run_script(self.run_dir)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(self.pngs(), ["attitude.png", "error.png"])

    def test_missing_column_names_file_and_column(self):
        write_telemetry(self.run_dir)
        path = os.path.join(self.run_dir, "telemetry.csv")
        with open(path, encoding="utf-8") as f:
            text = f.read()
        with open(path, "w", encoding="utf-8") as f:
            f.write(text.replace("ref_roll_deg", "ref_roll", 1))
        self.assert_one_error(run_script(self.run_dir), f"{path}:1:", "'ref_roll_deg'")

    def test_bad_number_names_file_line_and_column(self):
        write_telemetry(self.run_dir)
        path = os.path.join(self.run_dir, "telemetry.csv")
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
        fields = lines[9].split(",")
        fields[7] = "2.x"  # altitude_m of the 10th line
        lines[9] = ",".join(fields)
        with open(path, "w", encoding="utf-8") as f:
            f.write("\n".join(lines) + "\n")
        self.assert_one_error(run_script(self.run_dir), f"{path}:10:", "'altitude_m'", "'2.x'")

    def test_missing_telemetry(self):
        os.makedirs(self.run_dir)
        self.assert_one_error(run_script(self.run_dir), "telemetry not found",
                              os.path.join(self.run_dir, "telemetry.csv"))

    def test_missing_run_folder(self):
        self.assert_one_error(run_script(os.path.join(self.root, "nope")),
                              "run folder not found", "nope")


if __name__ == "__main__":
    unittest.main()
