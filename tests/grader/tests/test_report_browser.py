#!/usr/bin/env python3
"""report.html in a real browser: every picture loads and every test case is there.

    test_report_browser.py --build BUILD --work DIR

Grades the reference on three cases, opens OUT/report.html in headless Chromium (Debian's
`chromium`; opt-in: label `browser`, skipped with status 77 when Chromium is missing), reads
back what the page's own check recorded after loading, and saves a screenshot.
"""
import json
import re
import shutil
import subprocess
import sys

import project_paths  # noqa: E402  (puts the grader and casework on sys.path)
ROOT = project_paths.ROOT


def main() -> int:
    folders = project_paths.command_line_folders("build", "work")
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        print("skipped: no chromium (apt-get install chromium)")
        return 77
    out = folders["work"] / "report"
    shutil.rmtree(out, ignore_errors=True)
    subprocess.run([str(folders["build"] / "bin" / "grade"), "--assignment", str(ROOT / "assignments" / "monte-carlo"),
                    "--submission", "reference", "--out", str(out), "--quiet", "--cases", "A1.2-soft-shadow",
                    "A2.3-glass-caustic", "A1-end-to-end"], check=True)
    expected = len(json.loads((out / "results.json").read_text())["tests"])
    page = (out / "report.html").resolve().as_uri()
    browser = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--virtual-time-budget=5000"]
    dom = subprocess.run(browser + ["--dump-dom", page], capture_output=True, text=True, timeout=120).stdout
    subprocess.run(browser + [f"--screenshot={out / 'report.png'}", "--window-size=1200,2400", page],
                   capture_output=True, timeout=120)
    broken = re.search(r'data-broken-images="(\d+)"', dom)
    cases = re.search(r'data-cases="(\d+)"', dom)
    if not broken or not cases:
        print("FAILED: the page's load check did not run in Chromium")
        return 1
    print(f"{cases.group(1)} test cases shown (expected {expected}), {broken.group(1)} pictures failed to load; "
          f"screenshot {out / 'report.png'}")
    return 0 if broken.group(1) == "0" and int(cases.group(1)) == expected else 1


if __name__ == "__main__":
    sys.exit(main())
