"""Where the grader's tests find the project: one home for these paths.

Every test here imports it first (it lies beside them, so `python3 tests/grader/tests/test_x.py`
finds it), which puts the grader's modules (tests/grader/), its studies and the casework
package that the student's self-check shares (skeleton/grading/) on sys.path.
"""
import argparse
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[3]
GRADER = ROOT / "tests" / "grader"
FIXTURES = GRADER / "fixtures"
STUDIES = GRADER / "studies"

for _folder in (STUDIES, FIXTURES, ROOT / "skeleton" / "grading", GRADER):
    if str(_folder) not in sys.path:
        sys.path.insert(0, str(_folder))


def command_line_folders(*names: str, required: bool = True) -> dict:
    """The folders a test is given as `--NAME DIR` (ctest passes --build and --work), resolved,
    the work folder made; they are taken out of sys.argv, which keeps what unittest reads."""
    parser = argparse.ArgumentParser(add_help=False)
    for name in names:
        parser.add_argument(f"--{name}", required=required, type=pathlib.Path)
    known, rest = parser.parse_known_args()
    sys.argv[1:] = rest
    folders = {name: getattr(known, name).resolve() for name in names if getattr(known, name) is not None}
    if "work" in folders:
        folders["work"].mkdir(parents=True, exist_ok=True)
    return folders
