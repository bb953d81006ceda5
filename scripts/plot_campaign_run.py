#!/usr/bin/env python3
"""Plot one run of a scripted HIL campaign from its telemetry.

Usage:
    python3 scripts/plot_campaign_run.py RUN_FOLDER

Input:
    RUN_FOLDER/telemetry.csv    one header line, then one row per telemetry sample. Required
                                columns: t_s, pitch_deg, roll_deg, yaw_deg, ref_pitch_deg,
                                ref_roll_deg, ref_yaw_deg, altitude_m. Optional: cmd_1 .. cmd_N
                                (rotor commands), failsafe (non-zero while a failsafe is active);
                                other columns are ignored.

Outputs (PNG files in RUN_FOLDER, so the campaign report links them):
    attitude.png    angle and reference per axis, and altitude
    error.png       tracking error (angle - reference) per axis
    rotors.png      rotor commands, only when cmd_<n> columns exist
Failsafe periods, when a failsafe column exists, are shaded in every plot.

Every file written is reported on its own line, then "plots: <dir>". A missing folder or file,
a missing required column, or a row that is not numbers ends the script with exit status 2 and
one error line on stderr naming the file (and the column or line), writing nothing.

Only the standard library and matplotlib (Agg backend; numpy comes with it) are used; if this
interpreter has no matplotlib the script re-runs itself once with /usr/bin/python3.
"""

import csv
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_common import (PlotError, import_pyplot,  # noqa: E402
                         require, run_script)

PROG = "plot_campaign_run"
AXES = ("pitch", "roll", "yaw")
REQUIRED = ["t_s"] + [f"{a}_deg" for a in AXES] + [f"ref_{a}_deg" for a in AXES] + ["altitude_m"]
ROTOR_COLUMN = re.compile(r"^cmd_(\d+)$")


def read_telemetry(run_dir):
    """Return {column: list of floats} for the required and optional columns present."""
    require(os.path.isdir(run_dir), f"run folder not found: {run_dir}")
    path = os.path.join(run_dir, "telemetry.csv")
    require(os.path.isfile(path), f"telemetry not found: {path}")
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.reader(f)
            header = [name.strip() for name in next(reader, [])]
            require(header, f"{path}:1: empty file, expected a header line")
            for column in REQUIRED:
                require(column in header, f"{path}:1: missing column '{column}'")
            rotors = sorted((c for c in header if ROTOR_COLUMN.match(c)),
                            key=lambda c: int(ROTOR_COLUMN.match(c).group(1)))
            wanted = REQUIRED + rotors + (["failsafe"] if "failsafe" in header else [])
            indices = {c: header.index(c) for c in wanted}
            data = {c: [] for c in wanted}
            for row in reader:
                if not row or (len(row) == 1 and not row[0].strip()):
                    continue
                for column, i in indices.items():
                    require(i < len(row), f"{path}:{reader.line_num}: row has {len(row)} "
                                          f"fields, no column '{column}'")
                    try:
                        value = float(row[i])
                    except ValueError:
                        raise PlotError(f"{path}:{reader.line_num}: column '{column}': "
                                        f"not a number: {row[i]!r}") from None
                    data[column].append(value)
    except OSError as exc:
        raise PlotError(f"{path}: cannot read: {exc}") from exc
    except UnicodeDecodeError as exc:
        raise PlotError(f"{path}: not UTF-8 text: {exc}") from exc
    require(data["t_s"], f"{path}: no data rows")
    return data, rotors


def failsafe_spans(t, flags):
    """(start, end) times where the failsafe flag is non-zero."""
    spans, start = [], None
    for time_s, flag in zip(t, flags):
        active = not math.isnan(flag) and flag != 0
        if active and start is None:
            start = time_s
        elif not active and start is not None:
            spans.append((start, time_s))
            start = None
    if start is not None:
        spans.append((start, t[-1]))
    return spans


def shade(ax, spans, first):
    for k, (a, b) in enumerate(spans):
        ax.axvspan(a, b, color="C3", alpha=0.12, lw=0,
                   label="failsafe" if first and k == 0 else None)


def save(fig, plt, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(path)


def figure(plt, title, rows, spans):
    fig, axs = plt.subplots(rows, 1, sharex=True, figsize=(12, 2.3 * rows + 1), squeeze=False)
    axs = [row[0] for row in axs]
    fig.suptitle(title, fontsize=10)
    for i, ax in enumerate(axs):
        shade(ax, spans, i == 0)
        ax.grid(True, alpha=0.3)
    axs[-1].set_xlabel("time [s]")
    return fig, axs


def plot_attitude(plt, name, data, spans, path):
    fig, axs = figure(plt, f"{name}: attitude and reference", len(AXES) + 1, spans)
    t = data["t_s"]
    for ax, axis in zip(axs, AXES):
        ax.plot(t, data[f"{axis}_deg"], color="C0", lw=1.2, label=axis)
        ax.plot(t, data[f"ref_{axis}_deg"], color="C3", lw=1.0, ls="--", label="reference")
        ax.set_ylabel(f"{axis} [deg]")
        ax.legend(loc="upper right", fontsize=8)
    axs[-1].plot(t, data["altitude_m"], color="C2", lw=1.2)
    axs[-1].set_ylabel("altitude [m]")
    save(fig, plt, path)


def plot_error(plt, name, data, spans, path):
    fig, axs = figure(plt, f"{name}: tracking error (angle \u2212 reference)", len(AXES), spans)
    t = data["t_s"]
    for ax, axis in zip(axs, AXES):
        error = [a - r for a, r in zip(data[f"{axis}_deg"], data[f"ref_{axis}_deg"])]
        if axis == "yaw":  # heading wraps: 179 deg against -179 deg is 2 deg off, not 358
            error = [(e + 180.0) % 360.0 - 180.0 for e in error]
        finite = [abs(e) for e in error if not math.isnan(e)]
        peak = max(finite) if finite else float("nan")
        ax.plot(t, error, color="C1", lw=1.0, label=f"max |e| {peak:.3g} deg")
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_ylabel(f"e {axis} [deg]")
        ax.legend(loc="upper right", fontsize=8)
    save(fig, plt, path)


def plot_rotors(plt, name, data, rotors, spans, path):
    fig, axs = figure(plt, f"{name}: rotor commands", 1, spans)
    for i, column in enumerate(rotors):
        axs[0].plot(data["t_s"], data[column], color=f"C{i % 10}", lw=0.9, label=column)
    axs[0].set_ylabel("command")
    axs[0].legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    save(fig, plt, path)


def plot_run(run_dir):
    data, rotors = read_telemetry(run_dir)
    plt, _ = import_pyplot()
    name = os.path.basename(os.path.normpath(run_dir))
    spans = failsafe_spans(data["t_s"], data["failsafe"]) if "failsafe" in data else []
    plot_attitude(plt, name, data, spans, os.path.join(run_dir, "attitude.png"))
    plot_error(plt, name, data, spans, os.path.join(run_dir, "error.png"))
    if rotors:
        plot_rotors(plt, name, data, rotors, spans, os.path.join(run_dir, "rotors.png"))
    print(f"plots: {run_dir}")


def main(argv):
    return run_script(argv, PROG, __doc__, "RUN_FOLDER", plot_run, __file__)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
