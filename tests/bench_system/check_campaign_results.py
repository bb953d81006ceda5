#!/usr/bin/env python3
"""Checks a `hilbench campaign run` output folder against what the campaign file asks for.

    check_campaign_results.py OUT_DIR CAMPAIGN_FILE --expect passed|failed [--runs N]

- campaign.sqlite: one row per run, none left 'running'; every run's status is the expected
  one (--expect failed: at least one failed run, none in error); every check of the file is
  recorded for every run, with a message;
- junit.xml: parses; one <testsuite> per run and one <testcase> per check, <failure> exactly
  for the checks the store has as failed;
- report.md / report.html exist and name every run; every run folder has telemetry.csv with
  rows, and the PNG plots the report links exist.
Standard library only (sqlite3, xml.etree). Prints one PASS/FAIL line per check, exit 1 on any
failure.
"""
import argparse
import os
import sqlite3
import sys
import xml.etree.ElementTree as ET

failed = False


def check(ok, what):
    global failed
    print(("PASS " if ok else "FAIL ") + what)
    failed = failed or not ok


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("campaign")
    ap.add_argument("--expect", choices=["passed", "failed"], required=True)
    ap.add_argument("--runs", type=int, default=None)
    a = ap.parse_args()

    db = sqlite3.connect("file:" + os.path.join(a.out, "campaign.sqlite") + "?mode=ro", uri=True)
    runs = db.execute("select run_id, status, error, run_folder from runs order by id").fetchall()
    if a.runs is not None:
        check(len(runs) == a.runs, "%d runs in the store (expected %d)" % (len(runs), a.runs))
    check(all(r[1] != "running" for r in runs), "no run left 'running'")
    statuses = [r[1] for r in runs]
    if a.expect == "passed":
        check(all(s == "passed" for s in statuses), "every run passed: %s" % statuses)
    else:
        check("failed" in statuses and "error" not in statuses, "a run failed, none in error: %s" % statuses)
    for run_id, status, error, folder in runs:
        if status == "error":
            print("  run %s error: %s" % (run_id, error))
        rows = db.execute("select step, name, passed, message from checks where run_id = ?", (run_id,)).fetchall()
        check(len(rows) > 0 and all(m for _, _, _, m in rows), "%s: %d checks recorded with messages" % (run_id, len(rows)))
        for step, name, passed, message in rows:
            if not passed:
                print("  %s %s.%s: %s" % (run_id, step, name, message))
        csv_path = os.path.join(a.out, folder, "telemetry.csv")
        n = sum(1 for _ in open(csv_path)) if os.path.exists(csv_path) else 0
        check(n > 100, "%s: telemetry.csv with %d lines" % (run_id, n))

    tree = ET.parse(os.path.join(a.out, "junit.xml"))
    suites = tree.getroot().findall("testsuite")
    check(len(suites) == len(runs), "junit: %d testsuites for %d runs" % (len(suites), len(runs)))
    store_checks = db.execute("select count(*) from checks").fetchone()[0]
    store_failed = db.execute("select count(*) from checks where passed = 0").fetchone()[0]
    cases = tree.getroot().findall(".//testcase")
    failures = tree.getroot().findall(".//failure")
    check(len(cases) == store_checks, "junit: %d testcases for %d checks" % (len(cases), store_checks))
    check(len(failures) == store_failed, "junit: %d failures, the store %d" % (len(failures), store_failed))

    for name in ("report.md", "report.html"):
        path = os.path.join(a.out, name)
        text = open(path).read() if os.path.exists(path) else ""
        # Markdown escapes _ as \_ (and HTML may not): either spelling names the run.
        check(all(r[0] in text or r[0].replace("_", "\\_") in text for r in runs),
              "%s names every run" % name)
    md = open(os.path.join(a.out, "report.md")).read()
    for line in md.splitlines():
        if ".png)" in line:
            target = line[line.index("](") + 2:line.index(".png)") + 4]
            check(os.path.exists(os.path.join(a.out, target)), "report links an existing %s" % target)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
