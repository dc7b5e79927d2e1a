#!/usr/bin/env python3
"""How close a correct render comes to its reference: the measurement behind replayFloor.

    replay_floor_study.py --build BUILD --out CSV [--renders-per-case 40] [--jobs 2]

A submission may write a copy of the shipped reference image instead of rendering
(tests/docs/hostile-submissions.md). A render differs from the reference by its own noise, so
its block tests' mean z^2 (compare-images' meanSquaredBlockZ) is about 1; a copy's is about 0.
The manifest's replayFloor fails images below it. This study renders the reference solution
(trace-reference) at every render's grading budget with fresh grading-like seeds, compares
each render with its reference, and writes one row per render (render, seed,
meanSquaredBlockZ, closenessTests), plus one row per render for the reference's own mean
image (seed "copy"): what a replayer's image gives. It prints, per render, the smallest and
the median over the renders, their spread, and the chance of falling below the floor under
the chi-square law of that spread (variance 2/k: k degrees of freedom). A correct render
below the floor would be a false flag. Resumes from CSV if interrupted (rows already there
are kept). 40 renders per render of the manifest by default: a few minutes on 2 cores.
"""
from __future__ import annotations

import argparse
import concurrent.futures
import csv
import json
import math
import pathlib
import statistics
import subprocess
import sys
import tempfile

HERE = pathlib.Path(__file__).resolve().parent  # tests/grader/studies
ROOT = HERE.parents[2]
sys.path.insert(0, str(ROOT / "skeleton" / "grading"))
from casework import manifest as manifest_module  # noqa: E402

FIELDS = ["render", "seed", "meanSquaredBlockZ", "closenessTests"]


def compare(toolchain: dict, stats: pathlib.Path, image: pathlib.Path, units: int, out: pathlib.Path) -> dict:
    subprocess.run([toolchain["compareImages"], "test", "--reference", str(stats), "--units", str(units),
                    "--image", str(image), "--out", str(out), "--alpha", "0.001"], check=True, capture_output=True)
    return json.loads((out / "comparison.json").read_text())


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", type=pathlib.Path, required=True)
    parser.add_argument("--out", type=pathlib.Path, required=True)
    parser.add_argument("--renders-per-case", type=int, default=40)
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()
    toolchain = json.loads((args.build / "grading" / "toolchain.json").read_text())
    manifest = manifest_module.load(ROOT / "assignments" / "monte-carlo")
    # Every render: those the grader judges, and the shipped ones a student's self-check judges
    # where the grader uses a private variant instead; the floor applies to both.
    renders = dict(manifest.renders)
    done = set()
    if args.out.exists():
        with open(args.out) as file:
            done = {(row["render"], row["seed"]) for row in csv.DictReader(file)}
    new_file = not args.out.exists()
    out = open(args.out, "a", newline="")
    writer = csv.DictWriter(out, FIELDS)
    if new_file:
        writer.writeheader()
    work = pathlib.Path(tempfile.mkdtemp(prefix="replay-floor-"))

    def one(item):
        render, seed = item
        folder = work / f"{render.id}-{seed}"
        folder.mkdir()
        stats = manifest.reference_dir(render) / f"{render.id}.stats.json"
        if seed == "copy":
            image = manifest.reference_dir(render) / f"{render.id}.exr"
        else:
            image = folder / "render.exr"
            subprocess.run([toolchain["traceReference"], str(render.scene), "-o", str(image)] +
                           render.trace_arguments(int(seed)) + ["--threads", "1"], check=True, capture_output=True)
        comparison = compare(toolchain, stats, image, render.units, folder / "compare")
        subprocess.run(["rm", "-rf", str(folder)])
        return {"render": render.id, "seed": seed, "meanSquaredBlockZ": comparison["meanSquaredBlockZ"],
                "closenessTests": comparison["closenessTests"]}

    todo = [(render, "copy") for render in renders.values()]
    todo += [(render, str(manifest_module.seed_of(f"replay-floor-study:{render.id}:{k}")))
             for k in range(args.renders_per_case) for render in renders.values()]
    todo = [item for item in todo if (item[0].id, item[1]) not in done]
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        for row in pool.map(one, todo):
            writer.writerow(row)
            out.flush()
    out.close()
    subprocess.run(["rm", "-rf", str(work)])
    summarize(args.out, manifest.replay_floor)
    return 0


def summarize(path: pathlib.Path, floor: float) -> None:
    with open(path) as file:
        rows = list(csv.DictReader(file))
    print(f"| render | renders | smallest | median | spread (sd) | chi-square law's P(below {floor:g}) | "
          f"the reference image itself | below the floor {floor:g} |")
    print("|---|---|---|---|---|---|---|---|")
    for render in sorted({r["render"] for r in rows}):
        values = sorted(float(r["meanSquaredBlockZ"]) for r in rows if r["render"] == render and r["seed"] != "copy")
        copy = [float(r["meanSquaredBlockZ"]) for r in rows if r["render"] == render and r["seed"] == "copy"]
        if not values:
            continue
        spread = statistics.stdev(values) if len(values) > 1 else float("nan")
        print(f"| {render} | {len(values)} | {values[0]:.3f} | {statistics.median(values):.3f} | {spread:.3f} | "
              f"{chi_square_lower_tail(floor, 2 / spread ** 2):.1e} | {copy[0] if copy else float('nan'):.2g} | "
              f"{sum(v < floor for v in values)} |")


def chi_square_lower_tail(ratio: float, degrees: float) -> float:
    """P(X / k < ratio) for X chi-square with k degrees of freedom (Wilson-Hilferty): the
    model of mean z^2 whose k matches the measured spread (variance 2 / k)."""
    z = ((ratio ** (1 / 3)) - (1 - 2 / (9 * degrees))) / math.sqrt(2 / (9 * degrees))
    return 0.5 * math.erfc(-z / math.sqrt(2))


if __name__ == "__main__":
    sys.exit(main())
