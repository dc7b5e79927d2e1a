#!/usr/bin/env python3
"""A student's copy of the skeleton builds on its own, warning-free, and runs as the README says.

    build_skeleton_standalone.py --root REPO --work DIR [--generator NAME]

Copies skeleton/, assignments/ and handouts/ into DIR/s/ (what students receive), then runs
    cmake -S DIR/s/skeleton -B DIR/s/build && cmake --build DIR/s/build
and fails on any compiler warning. Finally runs the README's render command from
DIR/s/skeleton (with a tiny image): build/bin/trace ../assignments/... -o out/cornell.exr.
Exit status 0 when all of that works.
"""
import argparse
import pathlib
import shutil
import subprocess
import sys


def run(command, cwd=None, timeout=900):
    print("$ " + " ".join(str(part) for part in command), flush=True)
    result = subprocess.run(command, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    return result.returncode, result.stdout + result.stderr


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--root", required=True, type=pathlib.Path)
    parser.add_argument("--work", required=True, type=pathlib.Path)
    parser.add_argument("--generator", help="CMake generator (default: CMake's own default)")
    args = parser.parse_args()

    copy = args.work.resolve() / "s"
    shutil.rmtree(copy, ignore_errors=True)
    ignore = shutil.ignore_patterns("build", "build-*", "out", "__pycache__")
    for part in ("skeleton", "assignments", "handouts"):
        if (args.root / part).is_dir():
            shutil.copytree(args.root / part, copy / part, ignore=ignore)

    # The student's build dir sits inside the skeleton so that the README's paths hold.
    build = copy / "skeleton" / "build"
    configure = ["cmake", "-S", copy / "skeleton", "-B", build]
    if args.generator:
        configure += ["-G", args.generator]
    status, output = run(configure)
    if status != 0:
        print(output + "FAILED: the skeleton does not configure on its own")
        return 1
    status, output = run(["cmake", "--build", build, "-j", "2"])
    warnings = [line for line in output.splitlines() if "warning:" in line]
    if status != 0:
        print(output + "FAILED: the skeleton does not build on its own")
        return 1
    if warnings:
        print(output + f"FAILED: {len(warnings)} compiler warnings in the skeleton's build")
        return 1

    render = ["build/bin/trace", "../assignments/monte-carlo/scenes/cornell-spheres.ray", "-o", "out/cornell.exr",
              "--spp", "1", "--width", "16", "--quiet"]
    status, output = run(render, cwd=copy / "skeleton", timeout=300)
    if status != 0 or not (copy / "skeleton" / "out" / "cornell.png").is_file():
        print(output + "FAILED: the README's render command does not work in the student's copy")
        return 1
    print(output + "ok: the student's copy builds without warnings and renders")
    return 0


if __name__ == "__main__":
    sys.exit(main())
