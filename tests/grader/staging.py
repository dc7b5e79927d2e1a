"""What a submission's build reads of the grader's checkout, copied where the sandbox can read it.

The checkout may lie where the sandbox's unprivileged user cannot go: a clone in a mode-0700
home (/root/caustic, a user's home on Ubuntu, Gradescope's /autograder), or files made with
umask 077. Opening that home to every user would open the grader's private files too, so
instead the grader copies what the build needs (the framework's sources and CMake files, the
prebuilt framework library, the unit tests' sources and objects, the lights' layout probe) into
a folder beside the build's scratch, owned by the grader, modes 0755 and 0644, and builds
from that copy. In every isolation mode alike: under bubblewrap it is what is mounted, as
the unprivileged user it is what the compiler reads. The copy holds nothing private_paths()
lists, and none of the reference's objects either: those are copied into the scratch only for
the link step, after every compile step (submission_build.py). It is a few hundred KiB and a
few MiB of objects, copied once per submission.

The copy mirrors the absolute paths under its folder (STAGE/root/caustic/skeleton/framework),
so the exported CMake targets of the grader's build need one rewrite: each path below the
checkout or the build tree gets the folder's prefix.
"""
from __future__ import annotations

import os
import pathlib
import re
import shutil
import stat


def _inside(stage: pathlib.Path, path: pathlib.Path) -> pathlib.Path:
    return stage / pathlib.Path(os.path.abspath(path)).relative_to("/")


def _open_modes(path: pathlib.Path) -> None:
    """0755 for a folder or an executable, 0644 for any other file: whatever the umask was."""
    executable = path.is_dir() or path.stat().st_mode & stat.S_IXUSR
    path.chmod(0o755 if executable else 0o644)


def _copy(source: pathlib.Path, stage: pathlib.Path) -> pathlib.Path:
    """Copies a file, or a folder's regular files and folders (no links), to its place in the stage."""
    target = _inside(stage, source)
    target.parent.mkdir(parents=True, exist_ok=True)
    if source.is_dir():
        shutil.copytree(source, target, dirs_exist_ok=True,
                        ignore=lambda folder, names: [n for n in names if (pathlib.Path(folder) / n).is_symlink()])
    else:
        shutil.copyfile(source, target)
    return target


def stage_toolchain(toolchain: dict, stage: pathlib.Path) -> dict:
    """Copies what the sandboxed build reads into `stage` (made here, owned by the grader) and
    returns the toolchain with those paths in the copy. The other entries (the reference's
    sources and objects, the grader's programs) stay: only the grader reads them."""
    stage.mkdir()
    source_dir = pathlib.Path(toolchain["sourceDir"])
    core_targets = pathlib.Path(toolchain["coreTargets"])
    binary_dir = pathlib.Path(toolchain.get("binaryDir") or core_targets.parent.parent)
    skeleton = pathlib.Path(toolchain["skeletonDir"])
    for part in ("framework", "cmake", "student-files.txt"):
        _copy(skeleton / part, stage)
    view = dict(toolchain, skeletonDir=str(_inside(stage, skeleton)),
                coreLibrary=str(_copy(pathlib.Path(toolchain["coreLibrary"]), stage)))
    if "lightsAbiProbe" in toolchain:
        view["lightsAbiProbe"] = str(_copy(pathlib.Path(toolchain["lightsAbiProbe"]), stage))
    lists = [("testObjects", True), ("testDir", False)] if "testObjects" in toolchain else []
    for key, is_list in lists:
        original = pathlib.Path(toolchain[key])
        if not is_list:  # a folder
            view[key] = str(_copy(original, stage))
            continue
        copies = [_copy(pathlib.Path(p), stage) for p in original.read_text().split()]
        listed = _inside(stage, original)  # the list of the copies' paths
        listed.parent.mkdir(parents=True, exist_ok=True)
        listed.write_text("".join(f"{p}\n" for p in copies))
        view[key] = str(listed)
    # The exported targets: every path below the checkout or the build tree, into the copy
    # (longest prefix first, one pass, so a build tree inside the checkout moves once).
    prefixes = sorted({str(source_dir), str(binary_dir)}, key=len, reverse=True)
    pattern = re.compile("(?:" + "|".join(map(re.escape, prefixes)) + r')(?=[/";]|$)', re.M)
    text = pattern.sub(lambda m: str(stage) + m.group(0), core_targets.read_text())
    targets = _inside(stage, core_targets)
    targets.parent.mkdir(parents=True, exist_ok=True)
    targets.write_text(text)
    view["coreTargets"] = str(targets)
    _open_modes(stage)
    for folder, dirs, files in os.walk(stage):
        for name in dirs + files:
            _open_modes(pathlib.Path(folder) / name)
    missing = [p for p in re.findall(re.escape(str(stage)) + r'[^";$\s]*', text) if not pathlib.Path(p).exists()]
    if missing:
        raise RuntimeError(f"the grader's exported targets name {', '.join(missing)}, which the copy for the "
                           f"sandbox lacks (tests/grader/staging.py): a grader bug")
    return view
