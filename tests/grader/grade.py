#!/usr/bin/env python3
"""grade: the caustic autograder (tests/grader/README.md).

    grade --assignment assignments/monte-carlo --submission DIR --out OUT
    grade --assignment A --batch DIR --out OUT [--jobs N] [--shard k/n]
    grade --assignment A --regenerate-references [--only RENDER ...]

Exit status 0 when grading completed, whatever the score; 2 for a usage error; 3 when the
grader itself cannot run (bad manifest, stale reference, missing build) or was interrupted
(a step killed from outside twice) or stopped (SIGTERM or Ctrl-C: the scratch folder is
removed, and results.json then says the grading is not complete): one line says why. With
--batch, 3 when any submission's grading was interrupted (its row in summary.csv says so;
the others are graded) or the batch was stopped (it passes the signal on to its gradings).
With --require-full-score, 1 when a submission lost points.
"""
from __future__ import annotations

import argparse
import json
import os
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parents[1] / "skeleton" / "grading"))

from casework import manifest as manifest_module, reference_files  # noqa: E402
import references  # noqa: E402
from sandbox import GraderInterrupted  # noqa: E402
import stop_signals  # noqa: E402
from stop_signals import GraderStopped  # noqa: E402

EXIT_GRADER_CANNOT_RUN = 3


class GraderError(Exception):
    """The grader itself cannot run; the message says why and what to do."""


def parse_arguments(argv):
    parser = argparse.ArgumentParser(prog="grade", description=__doc__.split("\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--toolchain", required=True, type=pathlib.Path, help=argparse.SUPPRESS)
    parser.add_argument("--assignment", required=True, type=pathlib.Path,
                        help="the assignment's folder, holding grading.json (e.g. assignments/monte-carlo)")
    what = parser.add_mutually_exclusive_group(required=True)
    what.add_argument("--submission", help="a folder of student files, or 'reference' or 'skeleton'")
    what.add_argument("--batch", type=pathlib.Path, help="a folder with one sub-folder per submission")
    what.add_argument("--regenerate-references", action="store_true",
                      help="render every reference with the reference solution (instructors)")
    parser.add_argument("--out", type=pathlib.Path, help="where results.json, report.html (and summary.csv) go")
    parser.add_argument("--seed", type=int, help="grading seed (default: a fresh one; recorded in the results)")
    parser.add_argument("--jobs", type=int, default=1, help="submissions graded at once (--batch)")
    parser.add_argument("--shard", help="k/n: grade only the k-th of n equal shares of --batch (k from 1)")
    parser.add_argument("--only", nargs="+", help="with --regenerate-references: these renders only")
    parser.add_argument("--cases", nargs="+", help="grade only these test case ids")
    parser.add_argument("--time-limit", type=float, metavar="SECONDS",
                        help="bound on one submission's whole grading (default: the manifest's "
                             "gradingTimeLimitSeconds); cases not started by then score 0, and the output says so")
    parser.add_argument("--require-full-score", action="store_true", help="exit 1 unless every point was earned")
    parser.add_argument("--gradescope", action="store_true",
                        help="results.json for Gradescope: hidden cases' details stay hidden")
    parser.add_argument("--isolation", default="auto", choices=["auto", "bubblewrap", "user", "none"],
                        help="how submission code is confined (default: the strongest that works here)")
    parser.add_argument("--quiet", action="store_true", help="no progress line and no table")
    arguments = parser.parse_args(argv)
    if not arguments.regenerate_references and arguments.out is None:
        parser.error("--out is required to grade")
    if arguments.time_limit is not None and not arguments.time_limit > 0:
        parser.error("--time-limit must be a positive number of seconds")
    if arguments.seed is not None and not 0 < arguments.seed < manifest_module.REFERENCE_SEED_BASE:
        parser.error(f"--seed must be in [1, 2^62): seeds from 2^62 on are the references' own")
    return arguments


def load_toolchain(path: pathlib.Path) -> dict:
    try:
        toolchain = json.loads(path.read_text())
    except FileNotFoundError:
        raise GraderError(f"{path} is missing: build the project first (cmake --build --preset default)")
    for key in ("traceReference", "compareImages", "traceSkeleton", "coreLibrary"):
        if not pathlib.Path(toolchain[key]).is_file():
            raise GraderError(f"{toolchain[key]} is missing: build the project first (cmake --build --preset default)")
    # Without these, every submission would look like a compile error: say it is the grader's.
    for key in ("cxxCompiler", "cmake", "makeProgram"):
        if not os.access(toolchain[key], os.X_OK):
            raise GraderError(f"{toolchain[key]} (the {key} this build was configured with) is missing or not "
                              f"executable: install it (README's first command) and configure again")
    return toolchain


def main(argv=None) -> int:
    arguments = parse_arguments(argv if argv is not None else sys.argv[1:])
    try:
        toolchain = load_toolchain(arguments.toolchain)
        manifest = manifest_module.load(arguments.assignment)
        if arguments.regenerate_references:
            summary = references.regenerate(toolchain, manifest, only=arguments.only, show_progress=not arguments.quiet)
            for render_id, entry in summary.items():
                print(f"{render_id}: {entry['units']} units in {entry['seconds']} s")
            return 0
        import grading_run  # noqa: E402  (imported late: regeneration does not need it)
        seed = arguments.seed if arguments.seed is not None else manifest_module.fresh_grading_seed()
        if arguments.batch:
            import batch  # noqa: E402
            return batch.grade_batch(toolchain, manifest, arguments, seed)
        # SIGTERM (a job scheduler, `timeout`, a machine shutting down) would otherwise end
        # Python at once and leave the scratch folder, builds and renders, in the temp folder.
        stop_signals.stop_when_told()
        results = grading_run.grade_submission(toolchain, manifest, arguments.submission, arguments.out, seed,
                                               arguments)
        if arguments.require_full_score and results["score"] < results["max_score"]:
            return 1
        return 0
    except (GraderError, manifest_module.ManifestError, reference_files.StaleReference) as error:
        print(f"grade: {error}", file=sys.stderr)
        return EXIT_GRADER_CANNOT_RUN
    except (GraderInterrupted, GraderStopped) as error:
        print(f"grade: the grader was interrupted: {error}. results.json says the grading is not complete; "
              "grade this submission again.", file=sys.stderr)
        return EXIT_GRADER_CANNOT_RUN


if __name__ == "__main__":
    sys.exit(main())
