"""Helpers shared by the plotting scripts (plot_campaign.py, plot_campaign_run.py, plot_timing.py).

Not a script itself: each plotting script puts its own directory on sys.path and imports this
module, so it works from any working directory.

Only the standard library here; matplotlib and numpy are imported by import_pyplot(). If the
interpreter that runs a script has no matplotlib (e.g. a pyenv python3 shadowing Debian's),
reexec_with_system_python_if_needed() re-runs the script once with /usr/bin/python3, where
Debian's python3-matplotlib lives.
"""

import math
import os
import sys

SYSTEM_PYTHON = "/usr/bin/python3"
REEXEC_GUARD = "HILBENCH_PLOT_REEXEC"


class PlotError(Exception):
    """An input problem that ends the script with one error line."""


def require(condition, message):
    if not condition:
        raise PlotError(message)


def is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


# ---------------------------------------------------------------------------------------------
# matplotlib import (with a single re-exec to the Debian interpreter when it is missing here)


def reexec_with_system_python_if_needed(script):
    """Re-run `script` (the caller's __file__) with /usr/bin/python3 if this interpreter cannot
    import matplotlib; the command line arguments are passed on."""
    try:
        import matplotlib  # noqa: F401
        return
    except ImportError:
        pass
    if os.environ.get(REEXEC_GUARD) == "1" or not os.path.exists(SYSTEM_PYTHON):
        return
    if os.path.realpath(sys.executable) == os.path.realpath(SYSTEM_PYTHON):
        return
    os.environ[REEXEC_GUARD] = "1"
    sys.stdout.flush()
    os.execv(SYSTEM_PYTHON, [SYSTEM_PYTHON, os.path.abspath(script)] + sys.argv[1:])


def import_pyplot():
    """Return (pyplot, numpy) with the non-interactive Agg backend, or raise PlotError."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np
    except ImportError as exc:
        raise PlotError(
            f"cannot import matplotlib/numpy with {sys.executable} ({exc}); install Debian's "
            f"python3-matplotlib (apt-get install python3-matplotlib)") from exc
    return plt, np


def run_script(argv, prog, doc, argument, plot, script):
    """The command line of a plotting script that takes one folder: -h/--help prints doc, a
    wrong argument count is a usage error (status 2), a PlotError one error line (status 2).
    script is the caller's __file__ (for the re-run with the system python)."""
    if len(argv) == 2 and argv[1] in ("-h", "--help"):
        print(doc.strip())
        return 0
    if len(argv) != 2:
        print(f"{prog}: error: usage: {os.path.basename(argv[0])} {argument}", file=sys.stderr)
        return 2
    reexec_with_system_python_if_needed(script)
    try:
        plot(argv[1])
    except PlotError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return 2
    return 0
