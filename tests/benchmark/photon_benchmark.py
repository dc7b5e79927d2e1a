#!/usr/bin/env python3
"""Photon mapping against path tracing on cornell-spheres, at equal error and equal time.

1. photon-map-benchmark: photons traced/s, map build time, lookups/s (kd-tree vs R-tree).
2. Path tracing at a few spp: time and relMSE against the converged image; the time the
   path tracer needs for relMSE 0.01 is interpolated on relMSE ~ 1/time (variance only).
3. Photon mapping with the default settings and 1, 2, 4, 8 passes: time and relMSE; the
   first pass count that reaches 0.01 and its time, as a ratio to the path tracer's.
4. Equal time: the path tracer's relMSE in the photon mapper's time.

    photon_benchmark.py --bin build/bin --reference assignments/monte-carlo/references/cornell-spheres.path.exr
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

SCENE = "assignments/monte-carlo/scenes/cornell-spheres.ray"
TARGET = 0.01


def run(command):
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"photon_benchmark: {' '.join(command)} failed:\n{result.stderr}")
    return result.stdout + result.stderr


def render(args, out, extra):
    printed = run([os.path.join(args.bin, "trace-reference"), os.path.join(args.source, SCENE), "-o", out] + extra)
    seconds = float(re.search(r" in (\S+) s ", printed).group(1))
    error = float(re.search(r"relMSE (\S+)", run([os.path.join(args.bin, "image-error"), out, args.reference])).group(1))
    return seconds, error


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", required=True)
    parser.add_argument("--reference", required=True)
    parser.add_argument("--source", default=".")
    parser.add_argument("--photon-options", default="", help="extra options for --method photon")
    args = parser.parse_args()
    work = tempfile.mkdtemp(prefix="caustic-photon-bench-")

    print(run([os.path.join(args.bin, "photon-map-benchmark"), os.path.join(args.source, SCENE)]).rstrip())

    print("\npath tracing (all cores):")
    path_points = []
    for spp in (64, 256, 1024):
        seconds, error = render(args, os.path.join(work, f"path{spp}.exr"), ["--spp", str(spp), "--seed", "31"])
        path_points.append((seconds, error))
        print(f"  {spp:5d} spp  {seconds:7.2f} s  relMSE {error:.4f}")
    # relMSE * time is constant for an unbiased method: use the longest run, the least noisy.
    seconds, error = path_points[-1]
    path_time_to_target = seconds * error / TARGET
    print(f"  time to relMSE {TARGET}: {path_time_to_target:.2f} s (from relMSE x time of the 1024 spp run)")

    print("\nphoton mapping (defaults" + (f" + {args.photon_options}" if args.photon_options else "") + "):")
    reached = None
    for passes in (1, 2, 4, 8, 16):
        seconds, error = render(args, os.path.join(work, f"photon{passes}.exr"),
                                ["--method", "photon", "--passes", str(passes), "--seed", "31"] + args.photon_options.split())
        print(f"  {passes:3d} passes  {seconds:7.2f} s  relMSE {error:.4f}")
        if reached is None and error <= TARGET:
            reached = (passes, seconds)
    if reached:
        passes, seconds = reached
        print(f"  reaches relMSE {TARGET} with {passes} passes in {seconds:.2f} s: "
              f"{seconds / path_time_to_target:.2f} x the path tracer's time")
        spp = max(1, int(256 * seconds / path_points[1][0]))
        equal_seconds, equal_error = render(args, os.path.join(work, "path-equal.exr"), ["--spp", str(spp), "--seed", "32"])
        print(f"  path tracing in about the same time ({spp} spp, {equal_seconds:.2f} s): relMSE {equal_error:.4f}")
    else:
        print(f"  does not reach relMSE {TARGET} within 16 passes")


if __name__ == "__main__":
    main()
