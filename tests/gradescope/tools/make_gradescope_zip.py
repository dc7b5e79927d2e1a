#!/usr/bin/env python3
"""Makes the autograder zip to upload to Gradescope.

    python3 tests/gradescope/tools/make_gradescope_zip.py [--out build/gradescope/autograder.zip]
    cmake --build --preset default --target gradescope-zip     (the same)

The zip holds this working tree as it is: the files git tracks or would track (not the
ignored ones; without git, every file), less build folders, .git and caches; and
tests/gradescope/setup.sh and run_autograder again at its root, where Gradescope looks for
them. Nothing of build/: setup.sh builds the project on Gradescope's machine. Entries keep their executable bit and
carry a fixed date, so the same tree gives the same zip.
"""
import argparse
import os
import pathlib
import stat
import subprocess
import sys
import zipfile

ROOT = pathlib.Path(__file__).resolve().parents[3]
AT_ROOT = {"setup.sh": "tests/gradescope/setup.sh", "run_autograder": "tests/gradescope/run_autograder"}
FIXED_DATE = (2020, 1, 1, 0, 0, 0)


def excluded(relative: str) -> bool:
    parts = relative.split("/")
    return (parts[0].startswith("build") or parts[0] in (".git", "out") or "__pycache__" in parts
            or relative.endswith((".pyc", ".zip")))


def repository_files(root: pathlib.Path) -> list:
    try:
        listed = subprocess.run(["git", "-C", str(root), "ls-files", "-z", "--cached", "--others", "--exclude-standard"], capture_output=True, check=True).stdout
        files = [name for name in listed.decode().split("\0") if name]
    except (OSError, subprocess.CalledProcessError):
        files = [str(path.relative_to(root)) for path in root.rglob("*") if path.is_file()]
    return sorted(name for name in files if not excluded(name) and (root / name).is_file())


def add(archive: zipfile.ZipFile, path: pathlib.Path, name: str) -> None:
    info = zipfile.ZipInfo(name, FIXED_DATE)
    mode = 0o755 if os.stat(path).st_mode & stat.S_IXUSR else 0o644
    info.external_attr = (stat.S_IFREG | mode) << 16
    info.compress_type = zipfile.ZIP_DEFLATED
    archive.writestr(info, path.read_bytes())


def make(out: pathlib.Path, root: pathlib.Path = ROOT) -> list:
    """Writes the zip; returns its entries' names."""
    names = []
    out.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(out, "w") as archive:
        for name, source in AT_ROOT.items():
            add(archive, root / source, name)
            names.append(name)
        for name in repository_files(root):
            add(archive, root / name, name)
            names.append(name)
    return names


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", type=pathlib.Path, default=ROOT / "build" / "gradescope" / "autograder.zip")
    parser.add_argument("--root", type=pathlib.Path, default=ROOT, help=argparse.SUPPRESS)
    arguments = parser.parse_args(argv)
    names = make(arguments.out, arguments.root)
    print(f"{arguments.out}: {len(names)} files, {arguments.out.stat().st_size / 1e6:.1f} MB; upload it as the "
          "autograder of a Gradescope programming assignment (tests/gradescope/README.md)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
