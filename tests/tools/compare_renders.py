#!/usr/bin/env python3
"""Two trace programs render a scene with the same seed; their pixels must be bit-identical.

    compare_renders.py --compare compare_exr_pixels --scene S.ray --out DIR [--method photon] PROGRAM_A PROGRAM_B

Both render S at 48 pixels wide, 4 spp, seed 7, on 2 threads (photon: 2 passes of 5000 +
5000 photons); compare_exr_pixels then
compares every channel bit for bit (the headers differ: timings, solution name, build id).
Exit status 0 when identical.
"""
import argparse
import pathlib
import subprocess
import sys


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--compare", required=True)
    parser.add_argument("--scene", required=True, type=pathlib.Path)
    parser.add_argument("--out", required=True, type=pathlib.Path)
    parser.add_argument("--method", default="path", choices=["path", "photon"])
    parser.add_argument("programs", nargs=2)
    args = parser.parse_args()

    images = []
    for program in args.programs:
        image = args.out / f"{args.scene.stem}-{args.method}-{pathlib.Path(program).name}.exr"
        command = [program, str(args.scene), "-o", str(image), "--width", "48", "--spp", "4", "--seed", "7",
                   "--threads", "2", "--quiet", "--method", args.method]
        if args.method == "photon":
            command += ["--passes", "2", "--global-photons", "5000", "--caustic-photons", "5000"]
        result = subprocess.run(command, capture_output=True, text=True, timeout=300)
        if result.returncode != 0:
            print(f"$ {' '.join(command)}\n{result.stdout}{result.stderr}FAILED: exit status {result.returncode}")
            return 1
        images.append(str(image))
    result = subprocess.run([args.compare, *images], capture_output=True, text=True, timeout=60)
    print(result.stdout + result.stderr, end="")
    return result.returncode


if __name__ == "__main__":
    sys.exit(main())
