"""Helpers shared by the tests of the plotting scripts (test_plot_campaign.py,
test_plot_timing.py, test_plot_campaign_run.py); each test puts its own directory on sys.path and imports this module."""

import os
import subprocess
import sys


def matplotlib_available():
    """Whether this interpreter or /usr/bin/python3 (where the scripts re-run themselves when
    this one has no matplotlib) can import matplotlib."""
    for python in (sys.executable, "/usr/bin/python3"):
        if os.path.exists(python) and subprocess.run(
                [python, "-c", "import matplotlib"], capture_output=True).returncode == 0:
            return True
    return False


PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def assert_png(test, path):
    """path is a PNG file of more than 1000 bytes (a plot, not an empty canvas)."""
    test.assertTrue(os.path.isfile(path), f"{path} missing")
    with open(path, "rb") as f:
        test.assertEqual(f.read(8), PNG_MAGIC, f"{path} is not a PNG")
    test.assertGreater(os.path.getsize(path), 1000, path)
