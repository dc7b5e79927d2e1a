"""Where the grader's tests find the project: one home for these paths.

Every test here imports it first (it lies beside them, so `python3 tests/grader/tests/test_x.py`
finds it), which puts the grader's modules (tests/grader/), its studies and the casework
package that the student's self-check shares (skeleton/grading/) on sys.path.
"""
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[3]
GRADER = ROOT / "tests" / "grader"
FIXTURES = GRADER / "fixtures"
STUDIES = GRADER / "studies"

for _folder in (STUDIES, FIXTURES, ROOT / "skeleton" / "grading", GRADER):
    if str(_folder) not in sys.path:
        sys.path.insert(0, str(_folder))
