#!/usr/bin/env python3
"""The hover experiment's |e| < 0.1 deg held over long hovers, window by window.

The paper's hover claim is measured on 15-20 s records; a claim that holds only on some 20 s
windows of a longer hover holds by luck. This check flies the campaign's hover run for
--duration seconds per seed (`hilbench sim`, in-process, lockstep), drops the first --settle
seconds, cuts the rest into full --window second windows and fails unless, in every window of
every seed, the error the controller sees (its estimate minus the reference, the quantity the
paper measured) stays below --limit on every axis. The true error is printed, not judged (see
docs/paper-reproduction.md, "The true hover attitude is not within 0.1 deg").

  hover_windows.py --hilbench BIN --campaign FILE --out DIR [--run NAME] [--seeds 1 2 3]
                   [--duration 300] [--settle 30] [--window 20] [--limit 0.1]
"""
import argparse
import csv
import math
import os
import subprocess
import sys

AXES = ("pitch", "roll", "yaw")


def wrapped_deg(a):
    """a in (-180, 180]: a yaw error of 359.9 deg is 0.1 deg."""
    return (a + 180.0) % 360.0 - 180.0


def fly(args, seed):
    out = os.path.join(args.out, f"seed{seed}")
    cmd = [args.hilbench, "sim", "--campaign", args.campaign, "--run", args.run,
           "--set", f"bench.duration_s={args.duration}", "--set", "bench.settle_time_s=0",
           "--set", f"bench.seed={seed}", "--no-plots", "--out", out]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"hover_windows: `{' '.join(cmd)}` exited {done.returncode}:\n{done.stderr}")
    path = os.path.join(out, args.run, "timeseries.csv")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"hover_windows: {path} holds no samples")
    return path, rows


def windows(args, rows):
    """[(start_s, {axis: controller-seen max}, {axis: true max})] over full windows."""
    result = []
    start = args.settle
    while start + args.window <= args.duration + 1e-9:
        inside = [r for r in rows if start <= float(r["time_s"]) < start + args.window]
        seen = {a: max(abs(wrapped_deg(float(r[f"est_{a}_deg"]) - float(r[f"ref_{a}_deg"])))
                       for r in inside) for a in AXES}
        true = {a: max(abs(wrapped_deg(float(r[f"{a}_deg"]) - float(r[f"ref_{a}_deg"])))
                       for r in inside) for a in AXES}
        result.append((start, seen, true))
        start += args.window
    return result


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--hilbench", required=True)
    p.add_argument("--campaign", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--run", default="e_hover_experiment")
    p.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    p.add_argument("--duration", type=float, default=300.0)
    p.add_argument("--settle", type=float, default=30.0)
    p.add_argument("--window", type=float, default=20.0)
    p.add_argument("--limit", type=float, default=0.1)
    args = p.parse_args()
    if not args.settle + args.window <= args.duration:
        sys.exit("hover_windows: --duration leaves no full window after --settle")

    failures = 0
    for seed in args.seeds:
        path, rows = fly(args, seed)
        ws = windows(args, rows)
        if not ws or any(not math.isfinite(v) for _, s, _ in ws for v in s.values()):
            sys.exit(f"hover_windows: {path}: no full window or a non-finite error")
        bad = [(start, s) for start, s, _ in ws if any(s[a] >= args.limit for a in AXES)]
        worst = {a: max(s[a] for _, s, _ in ws) for a in AXES}
        worst_true = {a: max(t[a] for _, _, t in ws) for a in AXES}
        print(f"seed {seed}: {len(ws)} windows of {args.window:g} s, {len(bad)} with an axis >= "
              f"{args.limit:g} deg; worst controller-seen "
              + " / ".join(f"{worst[a]:.3f}" for a in AXES) + " deg, true "
              + " / ".join(f"{worst_true[a]:.3f}" for a in AXES) + " deg (pitch / roll / yaw)")
        for start, s in bad:
            print(f"  FAIL window {start:g}-{start + args.window:g} s: "
                  + ", ".join(f"{a} {s[a]:.3f}" for a in AXES if s[a] >= args.limit))
        failures += len(bad)
    if failures:
        print(f"FAIL: {failures} window(s) over {args.limit:g} deg")
        return 1
    print("PASS: every window within the limit")
    return 0


if __name__ == "__main__":
    sys.exit(main())
