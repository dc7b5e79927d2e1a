#!/usr/bin/env python3
"""Fairness to fix (a) of A1.2: a submission that keeps the original two-call Light interface
(tests/alternatives/two-call-lights: lights.h, lights.cpp, direct_lighting.cpp, correct; the
reference's other student files beside them) earns every point of A1.2 (both of its
image cases: through the interface it has, and through the pair), A1.3 and the two A1
end-to-end cases. Its A1.2 programs are built with the reference's two-call
direct_lighting.cpp, its direct_lighting.cpp runs over the reference's lights, whose
getDirection / getAttenuation pair shares one light point, and the end-to-end cases run its
own two files together.

    test_two_call_fix.py --build BUILD --work DIR
"""
import json
import shutil
import subprocess
import sys

import project_paths  # noqa: E402  (puts the grader and casework on sys.path)
ROOT = project_paths.ROOT


def main() -> int:
    folders = project_paths.command_line_folders("build", "work")
    out, submission = folders["work"] / "two-call", folders["work"] / "two-call-submission"
    shutil.rmtree(out, ignore_errors=True)
    shutil.rmtree(submission, ignore_errors=True)
    # A whole submission: the alternative's files over the reference's (a missing file
    # would be graded as the skeleton's stub).
    shutil.copytree(ROOT / "reference", submission)
    for path in (ROOT / "tests" / "alternatives" / "two-call-lights").iterdir():
        shutil.copyfile(path, submission / path.name)
    # (Its unit tests run in the default suite as the alternative-two-call-lights entries.)
    cases = ["A1.2-soft-shadow", "A1.2-soft-shadow-two-call", "A1.3-direct-light", "A1-end-to-end",
             "A1-soft-shadow-end-to-end"]
    subprocess.run([str(folders["build"] / "bin" / "grade"), "--assignment", str(ROOT / "assignments" / "monte-carlo"),
                    "--submission", str(submission), "--out", str(out), "--quiet", "--cases", *cases], check=True)
    tests = json.loads((out / "results.json").read_text())["tests"]
    failed = [f"{t['name']}: {t['output'][:400]}" for t in tests if t["status"] != "passed"]
    notes = tests[0]["output"]
    if failed or "two-call direct_lighting.cpp" not in notes:
        print("FAILED:\n" + "\n".join(failed) + "\nbuild notes:\n" + notes)
        return 1
    print(f"the two-call solution passed {len(tests) - 1} cases; build: {notes.splitlines()[-2]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
