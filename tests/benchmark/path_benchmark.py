#!/usr/bin/env python3
"""Speed and accuracy of `--method path` on cornell-spheres (the benchmark of issue 2).

Renders the canonical scene at 256x256 on all cores, several times with different seeds,
and reports the median render time, camera samples/s, rays/s and the relMSE against a
converged image of the same scene; then counts instructions per camera sample under
callgrind, which is repeatable on a noisy machine where seconds are not.

    path_benchmark.py --bin build/bin --reference assignments/monte-carlo/references/cornell-spheres.path.exr
"""
import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

SCENE = "assignments/monte-carlo/scenes/cornell-spheres.ray"


def run(command):
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"path_benchmark: {' '.join(command)} failed:\n{result.stderr}")
    return result.stdout + result.stderr


def header_number(text, name):
    match = re.search(rf"^\s+{name} (\S+)$", text, re.M)
    return float(match.group(1)) if match else None


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", required=True, help="folder with trace-reference and image-error")
    parser.add_argument("--reference", required=True, help="converged EXR of the scene")
    parser.add_argument("--source", default=".", help="repository root")
    parser.add_argument("--spp", type=int, default=256)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--program", default="trace-reference")
    args = parser.parse_args()

    trace = os.path.join(args.bin, args.program)
    image_error = os.path.join(args.bin, "image-error")
    scene = os.path.join(args.source, SCENE)
    work = tempfile.mkdtemp(prefix="caustic-bench-")
    seconds, errors, samples_per_s, rays_per_s = [], [], [], []
    for run_index in range(args.runs):
        out = os.path.join(work, f"run{run_index}.exr")
        printed = run([trace, scene, "-o", out, "--spp", str(args.spp), "--seed", str(9000 + run_index)])
        rates = re.search(r"in (\S+) s \((\S+) M samples/s, (\S+) M rays/s\)", printed)
        seconds.append(float(rates.group(1)))
        samples_per_s.append(float(rates.group(2)) * 1e6)
        rays_per_s.append(float(rates.group(3)) * 1e6)
        errors.append(header_number("\n" + run([image_error, out, args.reference]).replace("relMSE", "  relMSE"), "relMSE"))

    print(f"method path, cornell-spheres 256x256, {args.spp} spp, {os.cpu_count()} cores, {args.runs} runs (seeds 9000+)")
    print(f"  render seconds  median {statistics.median(seconds):.2f}  (min {min(seconds):.2f}, max {max(seconds):.2f})")
    print(f"  samples/s       median {statistics.median(samples_per_s) / 1e6:.2f} M")
    print(f"  rays/s          median {statistics.median(rays_per_s) / 1e6:.2f} M")
    print(f"  relMSE          median {statistics.median(errors):.4f}  (min {min(errors):.4f}, max {max(errors):.4f})")

    if shutil.which("valgrind"):
        out = os.path.join(work, "callgrind.exr")
        width, spp = 64, 8
        printed = run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={work}/callgrind.out", trace, scene,
                       "-o", out, "--width", str(width), "--spp", str(spp), "--threads", "1", "-q"])
        total = re.search(r"Collected : (\d+)", printed)
        if total:
            print(f"  instructions/sample {int(total.group(1)) / (width * width * spp):.0f}  "
                  f"(callgrind, {width}x{width}, {spp} spp, 1 thread, whole process)")
    else:
        print("  instructions/sample: valgrind not installed (apt-get install valgrind)")
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
