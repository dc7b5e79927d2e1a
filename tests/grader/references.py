"""The grading references: rendered by the reference solution, locked, and checked before use.

For every render of the manifest, `regenerate` makes, in the render's reference folder:
  <id>.exr         the reference's mean image (and per-pixel variance), for pictures
  <id>.stats.json  per block and region: mean and one unit's variance (compare-images reference)
and records in references.lock.json, beside them: the render's fingerprint (settings and
scene bytes), seeds, build id, unit count and SHA-256 of both files.

The threshold is the manifest's alone (familyAlpha, Sidak-corrected): heavy tails of a
correct render are handled by the confirmation render (casework/evaluate.py), which left a
per-render calibration of the threshold with nothing measurable to do (tests/docs/grader.md,
"The calibration, retired").
"""
from __future__ import annotations

import concurrent.futures
import hashlib
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "skeleton" / "grading"))
from casework import manifest as manifest_module  # noqa: E402
from casework.progress import ProgressLine  # noqa: E402
from casework.reference_files import (LOCK_NAME, StaleReference, files_of, read_lock, sha256,  # noqa: E402,F401
                                      verify)



def reference_seed(render_id: str, index: int) -> int:
    """The references' seeds: at or above REFERENCE_SEED_BASE, never a grading seed."""
    digest = int.from_bytes(hashlib.sha256(render_id.encode()).digest()[:4], "little")
    return manifest_module.REFERENCE_SEED_BASE + (digest << 24) + index


def _run(argv: list[str], what: str):
    result = subprocess.run(argv, capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"{what} failed (exit {result.returncode}):\n  {' '.join(argv)}\n{result.stderr.strip()}")
    return result


def write_lock(folder: pathlib.Path, lock: dict):
    folder.mkdir(parents=True, exist_ok=True)
    temporary = folder / (LOCK_NAME + ".partial")
    temporary.write_text(json.dumps(lock, indent=1, sort_keys=True) + "\n")
    temporary.replace(folder / LOCK_NAME)


def _render_reference(toolchain, manifest, render, work: pathlib.Path, jobs: int) -> tuple[list[str], int, list[pathlib.Path]]:
    """Renders the reference's images; returns (seeds, units per image, images)."""
    trace = toolchain["traceReference"]
    if render.method == "path":
        seed = reference_seed(render.id, 0)
        image = work / "reference.exr"
        _run([trace, str(render.scene), "-o", str(image)] +
             render.trace_arguments(seed, spp=manifest.reference_spp) + ["--threads", str(jobs)],
             f"rendering the reference of {render.id}")
        return [str(seed)], manifest.reference_spp, [image]
    # Photon mapping: independent single-pass renders, one process each, on every core.
    seeds = [reference_seed(render.id, k) for k in range(manifest.reference_passes)]

    def one(k_seed):
        k, seed = k_seed
        image = work / f"pass-{k:04d}.exr"
        _run([trace, str(render.scene), "-o", str(image)] + render.trace_arguments(seed, passes=1) +
             ["--threads", "1"], f"rendering pass {k} of the reference of {render.id}")
        return image

    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        images = list(pool.map(one, enumerate(seeds)))
    return [str(s) for s in seeds], 1, images


def _build_id(toolchain, stats: pathlib.Path, image: pathlib.Path, units: int, work: pathlib.Path) -> str:
    """The build id the reference's renders carry in their header (read by compare-images)."""
    out = work / "header"
    _run([toolchain["compareImages"], "test", "--reference", str(stats), "--units", str(units), "--image", str(image),
          "--out", str(out), "--alpha", "0.001"], "reading the reference render's header")
    return json.loads((out / "comparison.json").read_text()).get("header", {}).get("buildId", "?")


def regenerate(toolchain: dict, manifest, *, only: list[str] | None = None, jobs: int | None = None,
               show_progress: bool = True) -> dict:
    """Renders every reference of the manifest (or those named in `only`) and writes the locks."""
    jobs = jobs or os.cpu_count() or 1
    renders = [r for r in manifest.renders.values() if not only or r.id in only]
    progress = ProgressLine(len(renders), "references", enabled=show_progress)
    summary = {}
    for index, render in enumerate(renders):
        progress.update(index, render.id)
        start = time.monotonic()
        exr, stats = files_of(manifest, render)
        exr.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryDirectory(prefix=f"caustic-reference-{render.id}-") as scratch:
            work = pathlib.Path(scratch)
            seeds, units_each, images = _render_reference(toolchain, manifest, render, work, jobs)
            layout = work / "layout.json"
            layout.write_text(json.dumps(render.layout()))
            new_stats, new_exr = work / "stats.json", work / "mean.exr"
            argv = [toolchain["compareImages"], "reference", "--layout", str(layout), "--units", str(units_each),
                    "--out", str(new_stats)]
            if len(images) > 1:
                argv += ["--mean-out", str(new_exr)]
            else:
                shutil.copyfile(images[0], new_exr)
            _run(argv + [str(i) for i in images], f"reference statistics of {render.id}")
            build_id = _build_id(toolchain, new_stats, images[0], units_each, work)
            # Only now, with everything made, replace the old files (each by a rename).
            for made, final in ((new_exr, exr), (new_stats, stats)):
                shutil.copyfile(made, final.with_suffix(final.suffix + ".partial"))
                final.with_suffix(final.suffix + ".partial").replace(final)
        lock = read_lock(exr.parent)
        lock[render.id] = {
            "fingerprint": render.fingerprint(render.scene.read_text()),
            "scene": render.scene.name, "method": render.method, "units": units_each * len(images),
            "seeds": seeds, "buildId": build_id, "exrSha256": sha256(exr), "statsSha256": sha256(stats),
            "seconds": round(time.monotonic() - start, 1),
        }
        _drop_orphans(manifest, exr.parent, lock)
        write_lock(exr.parent, lock)
        summary[render.id] = lock[render.id]
    progress.finish()
    return summary


def renders_stored_in(manifest, folder: pathlib.Path) -> set[str]:
    """The ids of the manifest's renders whose references live in `folder`."""
    return {r.id for r in manifest.renders.values() if files_of(manifest, r)[0].parent == folder}


def _drop_orphans(manifest, folder: pathlib.Path, lock: dict):
    """Removes from `lock` (and from `folder`) the references of renders the manifest no
    longer defines (a render renamed or moved to the hidden cases): left behind, a hidden
    case's old reference would still ship in the student copy."""
    for render_id in sorted(set(lock) - renders_stored_in(manifest, folder)):
        del lock[render_id]
        for suffix in (".exr", ".stats.json"):
            (folder / (render_id + suffix)).unlink(missing_ok=True)
        print(f"references: removed {render_id} from {folder / LOCK_NAME} and its files: no render of the "
              "manifest names it", file=sys.stderr)


