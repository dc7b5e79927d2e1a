#!/usr/bin/env python3
"""Makes what students receive: skeleton/, handouts/ and assignments/, and nothing else.

    python3 tests/tools/make_student_copy.py OUT        (OUT must not exist, or be empty)

The hidden and after-due-date cases, their scenes and references live in tests/grader/hidden/,
so nothing of them is copied (tests/grader/tests/test_hidden_cases.py checks that); build trees,
out/ folders and Python caches are left behind. The copy is what the student-copy test
(tests/tools/build_skeleton_standalone.py) builds and checks, so a copy made here is one that
test has seen work. Zip OUT for the course page, or push it to the students' template repository.
"""
from __future__ import annotations

import argparse
import pathlib
import shutil
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
PARTS = ("skeleton", "handouts", "assignments")
LEFT_BEHIND = shutil.ignore_patterns("build", "build-*", "out", "__pycache__", ".tools")


def make_copy(root: pathlib.Path, destination: pathlib.Path) -> list[pathlib.Path]:
    """Copies the three folders of `root` into `destination`; returns the folders made."""
    if destination.exists() and any(destination.iterdir()):
        raise SystemExit(f"make_student_copy: {destination} is not empty; give a new folder")
    destination.mkdir(parents=True, exist_ok=True)
    made = []
    for part in PARTS:
        shutil.copytree(root / part, destination / part, ignore=LEFT_BEHIND)
        made.append(destination / part)
    return made


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=pathlib.Path, help="the new folder for the students' copy")
    arguments = parser.parse_args()
    make_copy(ROOT, arguments.out.resolve())
    print(f"the students' copy is in {arguments.out}: {', '.join(PARTS)}; students start with "
          f"{arguments.out / 'skeleton' / 'README.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
