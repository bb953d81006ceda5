#!/usr/bin/env python3
"""Checks how `hilbench campaign run` spread a campaign over several benches, from its results
store (campaign.sqlite) and its progress output (campaign_benches_netns.sh).

    check_campaign_benches.py OUT_DIR --benches b1,b2,b3 [--log RUNNER_LOG]
                              [--lost BENCH --killed-at UNIX_S]
    check_campaign_benches.py --throughput LABEL=OUT_DIR [LABEL=OUT_DIR ...]

- every run passed, and every bench of --benches took at least one (with --lost: every bench
  but the lost one took a run, and the lost one took none that it finished);
- --lost: the store holds a note starting "re-queued: bench BENCH" for exactly the run(s) that
  bench lost, each of which another bench then finished (and passed); no run on BENCH started
  after the kill; the progress output (--log) says "on BENCH: re-queued (re-queued: bench
  BENCH ...", and shows no run started on BENCH after that line;
- --throughput: prints runs per minute of wall time for each store: runs / (latest
  started_unix_s + duration_wall_s - earliest started_unix_s), a benchmark number, not a check.
Standard library only. One PASS/FAIL line per check; exit 1 on any failure.
"""
import argparse
import os
import re
import sqlite3
import sys

failed = False


def check(ok, what):
    global failed
    print(("PASS " if ok else "FAIL ") + what)
    failed = failed or not ok


def open_store(out):
    if not os.path.exists(os.path.join(out, "campaign.sqlite")):
        print("FAIL no results store %s/campaign.sqlite" % out)
        sys.exit(1)
    return sqlite3.connect("file:" + os.path.join(out, "campaign.sqlite") + "?mode=ro", uri=True)


def throughput(out):
    db = open_store(out)
    rows = db.execute("select bench_id, started_unix_s, duration_wall_s from runs "
                      "where started_unix_s is not null").fetchall()
    if not rows:
        return 0, 0.0, 0.0, set()
    first = min(r[1] for r in rows)
    last = max(r[1] + (r[2] or 0.0) for r in rows)
    wall = last - first
    return len(rows), wall, (60.0 * len(rows) / wall if wall > 0 else 0.0), {r[0] for r in rows}


def progress_lines(log):
    """The runner's progress lines: it redraws one terminal line with \\r and ESC[2K."""
    text = open(log, errors="replace").read().replace("\x1b[2K", "")
    return [l.strip() for l in re.split(r"[\r\n]", text) if l.strip()]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out", nargs="?")
    ap.add_argument("--benches", default="")
    ap.add_argument("--log")
    ap.add_argument("--lost")
    ap.add_argument("--killed-at", type=float)
    ap.add_argument("--throughput", nargs="+", metavar="LABEL=OUT_DIR")
    a = ap.parse_args()

    if a.throughput:
        print("throughput (runs per minute of wall time, from started_unix_s / duration_wall_s):")
        for item in a.throughput:
            label, out = item.split("=", 1)
            n, wall, per_min, benches = throughput(out)
            print("  %-28s %2d runs in %6.1f s on %d bench(es) %-14s -> %5.1f runs/min"
                  % (label, n, wall, len(benches), ",".join(sorted(benches)), per_min))
        return

    db = open_store(a.out)
    runs = db.execute("select run_id, bench_id, status, started_unix_s, duration_wall_s "
                      "from runs order by id").fetchall()
    benches = [b for b in a.benches.split(",") if b]
    statuses = [r[2] for r in runs]
    check(len(runs) > 0 and all(s == "passed" for s in statuses),
          "every run passed: %s" % statuses)
    took = {}
    for run_id, bench, *_ in runs:
        took.setdefault(bench, []).append(run_id)
    print("  runs per bench: %s" % ", ".join("%s %d" % (b, len(took.get(b, []))) for b in benches))
    for b in benches:
        if b == a.lost:
            continue
        check(b in took, "bench %s took a run (%d)" % (b, len(took.get(b, []))))
    check(set(took) <= set(benches), "no bench but %s took a run: %s" % (benches, sorted(took)))

    if not a.lost:
        return finish()
    notes = db.execute("select run_id, text from notes order by run_id, seq").fetchall()
    for run_id, text in notes:
        print("  note %s: %s" % (run_id, text))
    lost_notes = [(r, t) for r, t in notes if t.startswith("re-queued: bench %s " % a.lost)]
    check(len(lost_notes) == 1, "one note \"re-queued: bench %s ...\" in the store (%d)"
          % (a.lost, len(lost_notes)))
    # Besides: each judged run's real-time note, and a run its bench fell behind in run again
    # (campaign_runner.hpp, "Real-time validity").
    kinds = ("re-queued", "run again (")
    check(all(t.startswith(kinds) or " kept real time over the run" in t for _, t in notes),
          "every note is a re-queue, re-run or real-time note")
    by_id = {r[0]: r for r in runs}
    for run_id, _ in lost_notes:
        r = by_id.get(run_id)
        check(r is not None and r[1] != a.lost and r[2] == "passed",
              "the lost run %s was finished by another bench: %s"
              % (run_id, (r[1], r[2]) if r else "not in the store"))
    check(a.lost not in took, "bench %s finished no run (it was killed in its first): %s"
          % (a.lost, took.get(a.lost, [])))
    if a.killed_at is not None:
        late = [r[0] for r in runs if r[1] == a.lost and r[3] is not None and r[3] > a.killed_at]
        check(not late, "no run on %s started after the kill: %s" % (a.lost, late))
    if a.log:
        lines = progress_lines(a.log)
        marker = "on %s: re-queued (re-queued: bench %s " % (a.lost, a.lost)
        at = [i for i, l in enumerate(lines) if marker in l]
        check(len(at) == 1, "the runner's output says \"%s...\" (%d)" % (marker, len(at)))
        for i in at:
            print("  runner: %s" % lines[i])
        if at:
            later = [l for l in lines[at[0] + 1:] if re.search(r" on %s: started$" % re.escape(a.lost), l)]
            check(not later, "the runner's output shows no run started on %s after it: %s"
                  % (a.lost, later))
            requeued_run = lines[at[0]].split(" runs  ", 1)[-1].split(" on ", 1)[0]
            again = [l for l in lines[at[0] + 1:] if (" %s on " % requeued_run) in l and l.endswith(": started")]
            check(len(again) == 1, "the runner's output shows %s started again on another bench: %s"
                  % (requeued_run, again))
    return finish()


def finish():
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
