#!/usr/bin/env python3
"""Plot the results of a hilbench simulation campaign.

Usage:
    python3 scripts/plot_campaign.py OUT_DIR

Inputs (written by ``hilbench sim --campaign FILE --out OUT_DIR``):
    OUT_DIR/summary.json            campaign summary: {"campaign", "runs": [...]}; each run has
                                    "name", "description", "figure", "controller" ({"mode",
                                    "feedback", "rate_hz", ...}), "settle_time_s" and "axes"
                                    ({"pitch"|"roll"|"yaw": {"max_abs_error_deg",
                                    "effectiveness_delta", ...}}).
    OUT_DIR/<run>/timeseries.csv    one row per logged sample; the columns used here are
                                    time_s, ref_<axis>_deg, <axis>_deg, est_<axis>_deg (estimator
                                    runs only), e1_<axis>_deg, u_<axis>, u_no_<axis>, u_rc_<axis>
                                    and u_applied_<axis>.

Outputs (PNG files in OUT_DIR/plots/):
    <run>_response.png              true angle vs reference per axis (paper Fig. 4/5/6/8).
    <run>_inputs.png                u, u_NO, u_RC and u_applied per axis (paper Fig. 11).
    <run>_estimate.png              only for runs with controller.feedback == "estimator": true vs
                                    estimated angle with the reference +/-0.1 deg band (Fig. 10).
    error_comparison_delta_<d>.png  tracking error e1 of every run sharing one non-zero
                                    perturbation (per-axis effectiveness_delta), one line per run
                                    (paper Fig. 7/9). Linear y axis: e1 changes sign every half
                                    period, which a symlog axis turns into a square wave; each
                                    legend entry carries the run's max |e1| after settling (from
                                    summary.json) so small errors stay readable.
    summary_max_error.png           max |e1| per run and axis, grouped bars, log scale.

Every file written is reported on its own line, then "plots: <dir>". A missing or malformed
OUT_DIR or summary.json, or a time series missing a column, ends the script with exit status 2
and one error line on stderr; a run whose timeseries.csv is missing is skipped with a warning.

Only the standard library, matplotlib (Agg backend) and numpy are used. If the interpreter that
runs the script has no matplotlib (e.g. a pyenv python3 shadowing Debian's), the script re-runs
itself once with /usr/bin/python3, where Debian's python3-matplotlib lives.
"""

import csv
import json
import os
import sys
import textwrap

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_common import (PlotError, import_pyplot, is_number,  # noqa: E402
                         require, run_script)

AXES = ("pitch", "roll", "yaw")
AXIS_SUFFIXES = ("", "_no", "_rc", "_applied")  # u, u_NO, u_RC, u_applied
ESTIMATE_BAND_DEG = 0.1
PROG = "plot_campaign"


# ---------------------------------------------------------------------------------------------
# Inputs: summary.json and timeseries.csv


def load_summary(out_dir):
    """Read and validate OUT_DIR/summary.json; return its dict."""
    require(os.path.isdir(out_dir), f"output directory not found: {out_dir}")
    path = os.path.join(out_dir, "summary.json")
    require(os.path.isfile(path), f"summary not found: {path}")
    try:
        with open(path, encoding="utf-8") as f:
            summary = json.load(f)
    except (OSError, ValueError) as exc:
        raise PlotError(f"{path}: cannot read JSON: {exc}") from exc
    require(isinstance(summary, dict), f"{path}: top level is not an object")
    runs = summary.get("runs")
    require(isinstance(runs, list) and runs, f"{path}: 'runs' is missing or empty")
    names = set()
    for i, run in enumerate(runs):
        validate_run(path, i, run)
        require(run["name"] not in names, f"{path}: run name '{run['name']}' appears twice")
        names.add(run["name"])
    return summary


def validate_run(path, index, run):
    where = f"{path}: runs[{index}]"
    require(isinstance(run, dict), f"{where} is not an object")
    name = run.get("name")
    require(isinstance(name, str) and name and "/" not in name and name not in (".", ".."),
            f"{where}: 'name' is missing or not a plain file name")
    where = f"{path}: run '{name}'"
    require(isinstance(run.get("controller", {}), dict), f"{where}: 'controller' is not an object")
    axes = run.get("axes")
    require(isinstance(axes, dict), f"{where}: 'axes' is missing")
    for axis in AXES:
        entry = axes.get(axis)
        require(isinstance(entry, dict), f"{where}: 'axes.{axis}' is missing")
        for key in ("max_abs_error_deg", "effectiveness_delta"):
            require(is_number(entry.get(key)), f"{where}: 'axes.{axis}.{key}' is not a number")


def uses_estimator(run):
    return run.get("controller", {}).get("feedback") == "estimator"


def required_columns(run):
    columns = ["time_s"]
    for axis in AXES:
        columns += [f"ref_{axis}_deg", f"{axis}_deg", f"e1_{axis}_deg"]
        columns += [f"u{suffix}_{axis}" for suffix in AXIS_SUFFIXES]
        if uses_estimator(run):
            columns.append(f"est_{axis}_deg")
    return columns


def timeseries_path(out_dir, run):
    return os.path.join(out_dir, run["name"], "timeseries.csv")


def read_header(path):
    try:
        with open(path, newline="", encoding="utf-8") as f:
            return next(csv.reader(f), [])
    except OSError as exc:
        raise PlotError(f"{path}: cannot read: {exc}") from exc


def check_header(path, columns):
    header = read_header(path)
    for column in columns:
        require(column in header, f"{path}: missing column '{column}'")


def load_columns(path, columns, np):
    """Return {column: numpy array} for the named columns of one CSV file."""
    header = read_header(path)
    indices = [header.index(c) for c in columns]
    values = [[] for _ in columns]
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.reader(f)
        next(reader)
        for row in reader:
            if not row:
                continue
            try:
                for store, i in zip(values, indices):
                    store.append(float(row[i]))
            except (IndexError, ValueError) as exc:
                raise PlotError(f"{path}:{reader.line_num}: bad row ({exc})") from exc
    require(values[0], f"{path}: no data rows")
    return {c: np.asarray(v) for c, v in zip(columns, values)}


# ---------------------------------------------------------------------------------------------
# Plot helpers


def run_title(run, what):
    text = f"{run['name']}: {what}"
    if run.get("description"):
        text += f" \u2014 {run['description']}"
    if run.get("figure"):
        text += f" ({run['figure']})"
    return "\n".join(textwrap.wrap(text, 110))


def shade_settling(ax, run, first):
    """Grey span over the settling window that the metrics leave out."""
    settle = run.get("settle_time_s")
    if is_number(settle) and settle > 0:
        ax.axvspan(0, settle, color="0.9", zorder=0,
                   label="settling (not in metrics)" if first else None)


def outside_legend(ax):
    """Legend to the right of the plot area, so it never hides a curve."""
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, borderaxespad=0.0)


def axis_figure(plt, run, what):
    fig, axs = plt.subplots(len(AXES), 1, sharex=True, figsize=(13, 8))
    fig.suptitle(run_title(run, what), fontsize=10)
    for i, ax in enumerate(axs):
        shade_settling(ax, run, i == 0)
        ax.grid(True, alpha=0.3)
    axs[-1].set_xlabel("time [s]")
    return fig, axs


def save(fig, plt, path):
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(path)


# ---------------------------------------------------------------------------------------------
# The plots


def plot_response(plt, run, data, path):
    fig, axs = axis_figure(plt, run, "attitude responses")
    t = data["time_s"]
    for ax, axis in zip(axs, AXES):
        ax.plot(t, data[f"{axis}_deg"], color="C0", lw=1.2, label=f"{axis} (true)")
        ax.plot(t, data[f"ref_{axis}_deg"], color="C3", lw=1.0, ls="--", label="reference")
        ax.set_ylabel(f"{axis} [deg]")
        outside_legend(ax)
    fig.tight_layout()
    save(fig, plt, path)


def plot_inputs(plt, run, data, path):
    fig, axs = axis_figure(plt, run, "control inputs")
    t = data["time_s"]
    styles = (("", "u = u_NO + u_RC", dict(color="C0", lw=1.2)),
              ("_no", "u_NO (LQR)", dict(color="C1", lw=0.9)),
              ("_rc", "u_RC (compensator)", dict(color="C2", lw=0.9)),
              ("_applied", "u_applied (mixer)", dict(color="k", lw=0.8, ls="--")))
    for ax, axis in zip(axs, AXES):
        for suffix, label, style in styles:
            ax.plot(t, data[f"u{suffix}_{axis}"], label=label, **style)
        ax.set_ylabel(f"u {axis} [normalized]")
        outside_legend(ax)
    fig.tight_layout()
    save(fig, plt, path)


def fraction_in_band(t, values, ref, settle):
    mask = t >= settle
    if not mask.any():
        return float("nan")
    inside = abs(values[mask] - ref[mask]) <= ESTIMATE_BAND_DEG
    return 100.0 * inside.mean()


def plot_estimate(plt, run, data, path):
    fig, axs = axis_figure(plt, run, "true vs estimated attitude")
    t = data["time_s"]
    settle = run.get("settle_time_s") if is_number(run.get("settle_time_s")) else 0.0
    for ax, axis in zip(axs, AXES):
        ref, true, est = data[f"ref_{axis}_deg"], data[f"{axis}_deg"], data[f"est_{axis}_deg"]
        ax.fill_between(t, ref - ESTIMATE_BAND_DEG, ref + ESTIMATE_BAND_DEG, color="C2",
                        alpha=0.2, lw=0, label=f"reference \u00b1{ESTIMATE_BAND_DEG:g} deg")
        ax.plot(t, true, color="C0", lw=1.2,
                label=f"true ({fraction_in_band(t, true, ref, settle):.0f}% in band)")
        ax.plot(t, est, color="C1", lw=1.0, ls="--",
                label=f"estimate ({fraction_in_band(t, est, ref, settle):.0f}% in band)")
        ax.set_ylabel(f"{axis} [deg]")
        outside_legend(ax)
    axs[0].set_title(f"band share counted for t \u2265 {settle:g} s", fontsize=8, loc="left")
    fig.tight_layout()
    save(fig, plt, path)


def delta_key(run):
    return tuple(float(run["axes"][axis]["effectiveness_delta"]) for axis in AXES)


def delta_label(key):
    if all(d == key[0] for d in key):
        return f"{key[0]:+g}"
    return "_".join(f"{axis}{d:+g}" for axis, d in zip(AXES, key))


def plot_error_comparison(plt, key, members, path):
    """members: list of (run, {time_s, e1_<axis>_deg}) sharing one perturbation."""
    fig, axs = plt.subplots(len(AXES), 1, sharex=True, figsize=(13, 8))
    fig.suptitle(f"Tracking error e1 = angle \u2212 reference, effectiveness delta "
                 f"{delta_label(key)} (paper Fig. 7/9)", fontsize=10)
    shade_settling(axs[0], members[0][0], True)
    for ax in axs[1:]:
        shade_settling(ax, members[0][0], False)
    for ax, axis in zip(axs, AXES):
        for i, (run, data) in enumerate(members):
            mode = run.get("controller", {}).get("mode", "?")
            peak = run["axes"][axis]["max_abs_error_deg"]
            ax.plot(data["time_s"], data[f"e1_{axis}_deg"], color=f"C{i}", lw=1.0,
                    label=f"{run['name']} ({mode})\nmax |e1| {peak:.3g} deg")
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_ylabel(f"e1 {axis} [deg]")
        ax.grid(True, alpha=0.3)
        outside_legend(ax)
    axs[-1].set_xlabel("time [s]")
    fig.tight_layout()
    save(fig, plt, path)


def plot_max_error_bars(plt, np, campaign, runs, path):
    names = [run["name"] for run in runs]
    x = np.arange(len(names))
    width = 0.8 / len(AXES)
    fig, ax = plt.subplots(figsize=(max(8, 1.2 * len(names) + 2), 6))
    floor = 1e-6  # a zero error cannot sit on a log axis
    for i, axis in enumerate(AXES):
        values = [max(floor, run["axes"][axis]["max_abs_error_deg"]) for run in runs]
        offset = (i - (len(AXES) - 1) / 2) * width
        bars = ax.bar(x + offset, values, width, label=axis, color=f"C{i}")
        ax.bar_label(bars, labels=[f"{v:.3g}" for v in values], rotation=90, fontsize=7,
                     padding=2)
    ax.set_yscale("log")
    ax.set_xticks(x)
    ax.set_xticklabels(names, rotation=30, ha="right", fontsize=8)
    ax.set_ylabel("max |e1| after settling [deg] (log)")
    ax.set_title(f"Campaign {campaign}: maximum absolute tracking error per run and axis",
                 fontsize=10)
    ax.margins(y=0.15)
    ax.grid(True, axis="y", which="major", alpha=0.3)
    ax.legend(title="axis", fontsize=8)
    fig.tight_layout()
    save(fig, plt, path)


# ---------------------------------------------------------------------------------------------
# Driver


def available_runs(out_dir, runs):
    """Check every CSV header first; return the runs that have a time series (warn on others)."""
    present = []
    for run in runs:
        path = timeseries_path(out_dir, run)
        if not os.path.isfile(path):
            print(f"{PROG}: warning: skipping run '{run['name']}': {path} not found",
                  file=sys.stderr)
            continue
        check_header(path, required_columns(run))
        present.append(run)
    return present


def plot_error_comparisons(plt, errors_by_delta, plot_dir):
    """One comparison per non-zero perturbation shared by at least two runs."""
    for key, members in errors_by_delta.items():
        if not any(key):
            continue  # unperturbed runs: no sign of delta to compare under
        if len(members) < 2:
            print(f"{PROG}: note: delta {delta_label(key)} has a single run "
                  f"({members[0][0]['name']}); no error comparison", file=sys.stderr)
            continue
        path = os.path.join(plot_dir, f"error_comparison_delta_{delta_label(key)}.png")
        plot_error_comparison(plt, key, members, path)


def plot_campaign(out_dir):
    summary = load_summary(out_dir)
    runs = available_runs(out_dir, summary["runs"])
    plt, np = import_pyplot()
    plot_dir = os.path.join(out_dir, "plots")
    os.makedirs(plot_dir, exist_ok=True)
    errors_by_delta = {}  # delta tuple -> [(run, {time_s, e1_*}), ...]
    for run in runs:
        name = run["name"]
        data = load_columns(timeseries_path(out_dir, run), required_columns(run), np)
        plot_response(plt, run, data, os.path.join(plot_dir, f"{name}_response.png"))
        plot_inputs(plt, run, data, os.path.join(plot_dir, f"{name}_inputs.png"))
        if uses_estimator(run):
            plot_estimate(plt, run, data, os.path.join(plot_dir, f"{name}_estimate.png"))
        keep = ["time_s"] + [f"e1_{axis}_deg" for axis in AXES]
        errors_by_delta.setdefault(delta_key(run), []).append(
            (run, {c: data[c] for c in keep}))
        del data
    plot_error_comparisons(plt, errors_by_delta, plot_dir)
    if runs:
        path = os.path.join(plot_dir, "summary_max_error.png")
        plot_max_error_bars(plt, np, summary.get("campaign", "?"), runs, path)
    print(f"plots: {plot_dir}")


def main(argv):
    return run_script(argv, PROG, __doc__, "OUT_DIR", plot_campaign, __file__)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
