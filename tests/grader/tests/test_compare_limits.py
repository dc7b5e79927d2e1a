#!/usr/bin/env python3
"""compare-images reads a submission's image within bounds (evaluate.run_compare).

A render's EXR is the submission's output: a 130 KB header declaring 16384 x 16384 pixels
in 40 channels once made compare-images allocate gigabytes before it refused the file.
- With the built compare-images (--build): such a header is refused on its size, naming
  both sizes, and the comparison's peak memory stays small.
- With stand-ins (no build): the limits are applied to the comparison's process, and a
  comparison that runs past them refuses the image instead of ending the grading.

    python3 test_compare_limits.py --work DIR [--build BUILD]
"""
import argparse
import json
import pathlib
import resource
import struct
import sys
import unittest

import project_paths  # noqa: E402  (puts the grader and casework on sys.path)
ROOT = project_paths.ROOT
from casework import evaluate  # noqa: E402

REFERENCES = ROOT / "assignments" / "monte-carlo" / "references" / "grading"
WORK = BUILD = None


def exr_header_only(path: pathlib.Path, side: int, channels: int):
    """A scan-line OpenEXR file with its header and an offset table of zeros, no pixels:
    what a hostile program leaves in place of its render (OpenEXR's file layout document)."""
    def attribute(name: str, kind: str, value: bytes) -> bytes:
        return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(value)) + value

    channel_list = b"".join(f"c{c}".encode() + b"\0" + struct.pack("<iB3xii", 2, 0, 1, 1)
                            for c in range(channels)) + b"\0"  # FLOAT, linear 0, sampling 1 x 1
    window = struct.pack("<4i", 0, 0, side - 1, side - 1)
    header = (struct.pack("<ii", 20000630, 2) + attribute("channels", "chlist", channel_list) +
              attribute("compression", "compression", b"\0") + attribute("dataWindow", "box2i", window) +
              attribute("displayWindow", "box2i", window) + attribute("lineOrder", "lineOrder", b"\0") +
              attribute("pixelAspectRatio", "float", struct.pack("<f", 1)) +
              attribute("screenWindowCenter", "v2f", struct.pack("<2f", 0, 0)) +
              attribute("screenWindowWidth", "float", struct.pack("<f", 1)) + b"\0")
    path.write_bytes(header + bytes(8 * side))  # one zero offset per scan line


def script(name: str, body: str) -> str:
    path = WORK / name
    path.write_text("#!/bin/sh\n" + body + "\n")
    path.chmod(0o755)
    return str(path)


def compare(program: str, image: pathlib.Path, out: pathlib.Path) -> dict:
    out.mkdir(parents=True, exist_ok=True)
    render = "cornell-spheres.path"
    return evaluate.run_compare(program, REFERENCES / f"{render}.stats.json", REFERENCES / f"{render}.exr", image,
                                8, 0.001, out)


class StandInTests(unittest.TestCase):
    def test_the_comparison_runs_under_memory_and_cpu_limits(self):
        out = WORK / "limits"
        out.mkdir(exist_ok=True)
        probe = script("probe-limits", f'printf \'{{"limits": "%s %s"}}\' "$(ulimit -v)" "$(ulimit -t)" '
                                       f'> "{out}/comparison.json"')
        limits = compare(probe, WORK / "any.exr", out)["limits"].split()
        self.assertEqual(int(limits[0]), evaluate.COMPARE_MEMORY_BYTES >> 10)  # ulimit -v is in KiB
        self.assertEqual(int(limits[1]), evaluate.COMPARE_CPU_SECONDS)

    def test_a_comparison_killed_by_its_limits_refuses_the_image(self):
        killed = script("killed-by-limit", "kill -XCPU $$")  # what the CPU limit sends
        comparison = compare(killed, WORK / "render.exr", WORK / "killed")
        self.assertFalse(comparison["passed"])
        self.assertIn("render.exr could not be compared within the comparison's limits", comparison["imageProblems"][0])
        self.assertEqual(json.loads((WORK / "killed" / "comparison.json").read_text()), comparison)
        verdict = evaluate.judge(comparison, ("A1.5",), 8)
        self.assertEqual(verdict.kind, "refused")

    def test_a_comparison_past_its_wall_time_refuses_the_image(self):
        saved, evaluate.COMPARE_WALL_SECONDS = evaluate.COMPARE_WALL_SECONDS, 1
        try:
            comparison = compare(script("sleeps", "exec sleep 30"), WORK / "render.exr", WORK / "slow")
        finally:
            evaluate.COMPARE_WALL_SECONDS = saved
        self.assertIn("within 1 s", comparison["imageProblems"][0])


class CompareImagesTests(unittest.TestCase):
    def test_a_header_declaring_a_huge_image_is_refused_without_allocating(self):
        if BUILD is None:
            self.skipTest("needs --build")
        hostile = WORK / "render.exr"
        exr_header_only(hostile, 16384, 40)
        before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        comparison = compare(str(BUILD / "bin" / "compare-images"), hostile, WORK / "huge")
        peak_kib = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        self.assertFalse(comparison["passed"])
        self.assertIn("is 16384x16384, expected 64x64", comparison["imageProblems"][0])
        self.assertEqual(evaluate.judge(comparison, ("A1.5",), 8).kind, "refused")
        # Read in full it would need 40 GiB; its header alone needs almost nothing.
        self.assertLess(max(peak_kib, before), 256 << 10, "compare-images' peak memory (KiB)")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--work", type=pathlib.Path, required=True)
    parser.add_argument("--build", type=pathlib.Path)
    arguments, rest = parser.parse_known_args()
    WORK, BUILD = arguments.work.resolve(), arguments.build
    WORK.mkdir(parents=True, exist_ok=True)
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
