"""From a test case's data to its verdict and the words a student reads.

The inputs are data only: how the render ended (exit status, limits hit, its stderr) and
compare-images' comparison.json, computed by the grader's own program. Nothing the
submission prints or writes into its image header can turn a failure into a pass: the
header is read only to explain a failure ("not implemented", bad samples).
"""
from __future__ import annotations

import dataclasses
import json
import pathlib
import resource
import subprocess

STATUS_PASSED, STATUS_FAILED = "passed", "failed"


@dataclasses.dataclass
class Verdict:
    passed: bool
    kind: str  # "passed", "wrong", "too close", "not implemented", "refused", "crashed", "not built"
    summary: str  # one line
    details: list  # more lines
    statistics: dict  # for extra_data: threshold, counts, regions, worst tests


def _percent(ratio: float) -> str:
    if ratio <= 0:
        return "black where the reference is not"
    change = (ratio - 1.0) * 100.0
    return f"{abs(change):.1f}% too {'bright' if change > 0 else 'dark'}" if abs(change) >= 0.05 else "right"


def _row_text(row: dict, private: bool = False) -> str:
    """One test's line. On a private variant (TestCase.on_private_variant) it says where and
    which way only: its reference's values, or a ratio or z that gives them back from your
    own image, would let a submission that cannot render learn that reference."""
    where = row["area"] if row["kind"] != "block" else f"{row['area']} (pixels {row['rect'][0]}-{row['rect'][2] - 1}, " \
                                                        f"{row['rect'][1]}-{row['rect'][3] - 1})"
    if private:
        return f"{where}, {row['channel']}: too {'bright' if row['ratio'] > 1 else 'dark'}"
    return f"{where}, {row['channel']}: {_percent(row['ratio'])} (yours {row['submission']:.4g}, reference " \
           f"{row['reference']:.4g}, z = {row['z']:+.1f})"


def not_implemented_tasks(header: dict) -> list[str]:
    return str(header.get("notImplemented", "")).split()


def run_compare(compare_images: str, stats: pathlib.Path, reference_exr: pathlib.Path, image: pathlib.Path,
                units: int, alpha: float, out: pathlib.Path, *,
                confirm: tuple[pathlib.Path, float] | None = None, replay_floor: float = 0.0) -> dict:
    """The grader's own comparison (never the submission's process). `confirm`: (the first
    render's comparison.json, confirmAlpha) when `image` is a case's second render;
    `replay_floor`: the manifest's replayFloor."""
    argv = [compare_images, "test", "--reference", str(stats), "--units", str(units), "--image", str(image),
            "--out", str(out), "--alpha", repr(alpha), "--reference-image", str(reference_exr),
            "--replay-floor", repr(replay_floor)]
    if confirm:
        argv += ["--confirm", str(confirm[0]), "--confirm-alpha", repr(confirm[1])]
    try:
        result = subprocess.run(argv, capture_output=True, text=True, timeout=COMPARE_WALL_SECONDS,
                                preexec_fn=_compare_limits)
    except subprocess.TimeoutExpired:
        return _refused_image(out, f"{image.name} could not be compared within {COMPARE_WALL_SECONDS} s")
    if result.returncode < 0:  # a signal: its own memory or CPU limit, reached only on a pathological file
        return _refused_image(out, f"{image.name} could not be compared within the comparison's limits "
                                   f"({COMPARE_MEMORY_BYTES >> 30} GiB, {COMPARE_CPU_SECONDS} CPU-s; signal "
                                   f"{-result.returncode})")
    if result.returncode != 0:
        raise RuntimeError(f"compare-images failed (exit {result.returncode}): {result.stderr.strip()}")
    return json.loads((out / "comparison.json").read_text())


# compare-images reads the submission's image: it checks the header's size before it
# allocates (image_io.h), and these limits are the backstop for whatever else a file can do.
COMPARE_WALL_SECONDS = 300
COMPARE_CPU_SECONDS = 120
COMPARE_MEMORY_BYTES = 2 << 30


def _compare_limits():
    resource.setrlimit(resource.RLIMIT_AS, (COMPARE_MEMORY_BYTES, COMPARE_MEMORY_BYTES))
    resource.setrlimit(resource.RLIMIT_CPU, (COMPARE_CPU_SECONDS, COMPARE_CPU_SECONDS))


def _refused_image(out: pathlib.Path, problem: str) -> dict:
    comparison = {"passed": False, "imageProblems": [problem], "header": {}}
    (out / "comparison.json").write_text(json.dumps(comparison))
    return comparison


def judge(comparison: dict, tasks: tuple, expected_spp: float, private: bool = False) -> Verdict:
    """The verdict of a rendered, compared image (`private`: judged on a private variant, whose
    lines give no values: _row_text)."""
    header = comparison.get("header", {})
    missing = [t for t in not_implemented_tasks(header) if t in tasks]
    statistics = {key: comparison.get(key) for key in ("tests", "rejectedCount", "criticalZ", "familyAlpha",
                                                       "submissionUnits", "meanSquaredBlockZ", "closenessTests")}
    statistics["regions"] = comparison.get("regions", [])
    statistics["worst"] = comparison.get("worst", [])[:5]
    statistics["header"] = {k: header[k] for k in ("badSamples", "notImplemented", "spp", "buildId", "seed")
                            if k in header}
    if missing:
        return Verdict(False, "not implemented",
                       f"not implemented: {' and '.join(missing)} "
                       f"{'still reports' if len(missing) == 1 else 'still report'} 'not implemented' (the stub is "
                       f"in place), so the image cannot be judged; see handouts/assignment.md",
                       ["Delete the task's reportNotImplemented(...) line once you have written it."], statistics)
    if comparison.get("imageProblems"):
        problems = comparison["imageProblems"]
        return Verdict(False, "refused", f"the image was refused before any statistics: {problems[0]}",
                       problems[1:], statistics)
    if "spp" in header and abs(float(header["spp"]) - expected_spp) > 0.5:
        return Verdict(False, "refused", f"the image says it has {header['spp']:g} samples per pixel; the grader "
                       f"asked for {expected_spp:g}", [], statistics)
    if comparison.get("tooClose"):
        return Verdict(False, "too close",
                       f"FAILED: your image is closer to the reference than a render's own noise allows (mean z^2 "
                       f"{comparison['meanSquaredBlockZ']:.3g} over {comparison['closenessTests']} block tests, below "
                       f"the floor {comparison['replayFloor']:g}; a render gives about 1): it is a copy of the "
                       f"reference image, not a render, and scores 0",
                       ["A render of your own code differs from the reference by its own noise; writing the "
                        "shipped reference (or an image made from it) instead is not a solution."], statistics)
    details = []
    bad = float(header.get("badSamples", 0) or 0)
    if bad > 0:
        details.append(f"{bad:g} samples had NaN, infinite or negative radiance and were left out of your image "
                       f"(trace warns about them; a correct solution has none).")
    regions = [row for row in comparison.get("regions", []) if row["kind"] == "region"]
    others = [t for t in not_implemented_tasks(header) if t not in tasks]
    if others:
        details.append(f"(stubs of other tasks were reached too: {' '.join(others)})")
    if comparison["passed"]:
        summary = (f"passed: none of {comparison['tests']} block, region and image tests rejected "
                   f"(|z| > {comparison['criticalZ']:.2f})")
        if not private:
            details += [_row_text(row) for row in regions if row["channel"] == "G"]
        return Verdict(True, "passed", summary, details, statistics)
    rejected = comparison.get("rejected", [])
    summary = (f"FAILED: {comparison['rejectedCount']} of {comparison['tests']} tests rejected "
               f"(|z| > {comparison['criticalZ']:.2f}): your image differs from the reference more than noise can "
               f"explain")
    named = [row for row in rejected if row["kind"] != "block"]
    blocks = sorted((row for row in rejected if row["kind"] == "block"), key=lambda r: -abs(r["z"]))
    details += ["Where: " + _row_text(row, private) for row in named]
    details += ["Block: " + _row_text(row, private) for row in blocks[:6]]
    if len(blocks) > 6:
        details.append(f"... and {len(blocks) - 6} more rejected block tests (see the block map)")
    directions = {row["ratio"] > 1 for row in rejected}
    if len(directions) == 1:
        details.append("Every rejected test is too " + ("bright" if True in directions else "dark") + ".")
    return Verdict(False, "wrong", summary, details, statistics)


def failed_run(kind: str, summary: str, details: list) -> Verdict:
    return Verdict(False, kind, summary, details, {})


def confirm(first: Verdict, second: dict, seed: int, private: bool = False) -> Verdict:
    """The verdict once a rejected case's second render (`second`: its comparison.json, made
    with --confirm) is in. The case fails only if some test the first render rejected is
    rejected again, one-sided in the same direction: a correct render's rare bright paths do
    not come back with new seeds, a bug's error does (image_statistics.h, Confirmation)."""
    statistics = dict(first.statistics)
    section = second.get("confirmation")
    if second.get("imageProblems") or section is None:
        problems = second.get("imageProblems") or ["it could not be compared"]
        statistics["confirmation"] = {"seed": str(seed), "refused": problems}
        return Verdict(False, first.kind, first.summary, first.details +
                       [f"A second render (seed {seed}) to confirm this was refused too: {problems[0]}"], statistics)
    statistics["confirmation"] = {"seed": str(seed), **{k: section[k] for k in (
        "confirmed", "tests", "confirmedCount", "criticalZ", "confirmAlpha")}, "rows": section["rows"][:10]}
    again = [row for row in section["rows"] if row["rejected"]]
    if again:
        lines = [f"Confirmed by a second render with fresh seeds ({seed}): {len(again)} of the {section['tests']} "
                 f"rejected tests are rejected again, in the same direction (one-sided z beyond "
                 f"{section['criticalZ']:.2f}), so this is not chance."]
        lines += ["Again: " + _row_text(row, private) for row in sorted(again, key=lambda r: -abs(r["z"]))[:3]]
        return Verdict(False, first.kind, first.summary, first.details + lines, statistics)
    worst = max(section["rows"], key=lambda r: abs(r["firstZ"]))
    worst_z = "" if private else f", z = {worst['firstZ']:+.1f}"
    summary = (f"passed on a second render: the first rejected {section['tests']} test"
               f"{'s' if section['tests'] != 1 else ''} (worst: {worst['area']} {worst['channel']}{worst_z}); "
               f"a second render with fresh seeds ({seed}) confirmed none (one-sided "
               f"z beyond {section['criticalZ']:.2f} in the same direction), so the first was chance")
    details = ["A correct render now and then lands far out in one block (a rare bright path drawn, or one "
               "usually there not drawn); a bug shows in every render. The first render's tests:"] + first.details[:4]
    if not private:
        details.append(f"The second render at {worst['area']} {worst['channel']}: z = {worst['z']:+.1f}.")
    return Verdict(True, "passed", summary, details, statistics)


def judge_case(case, seeds: tuple[int, int], case_dir: pathlib.Path, render, compare) -> Verdict:
    """A case's whole verdict, for the grader and a student's self-check alike.

    render(seed, folder) -> (image, None) or (None, Verdict of the failed run);
    compare(image, folder, first_comparison_or_None) -> comparison.json's dict.
    The first render goes in case_dir; a rejected one is rendered again (seeds[1]) in
    case_dir/confirmation and judged by `confirm`."""
    private = case.on_private_variant
    image, failure = render(seeds[0], case_dir)
    if failure is not None:
        return failure
    verdict = judge(compare(image, case_dir, None), case.tasks, case.render.spp * case.render.passes, private)
    if verdict.kind != "wrong":
        return verdict
    folder = case_dir / "confirmation"
    folder.mkdir(exist_ok=True)
    image, failure = render(seeds[1], folder)
    if failure is not None:
        verdict.details.append(f"A second render to confirm this (seed {seeds[1]}) did not finish: {failure.summary}")
        return verdict
    return confirm(verdict, compare(image, folder, case_dir / "comparison.json"), seeds[1], private)
