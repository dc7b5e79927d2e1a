"""What submission code must never read: the paths every Sandbox of a grading is given as hide=.

Under bubblewrap the program sees only its mounts and its scratch folder, so these are out of
sight anyway (hide= covers them again should a mount ever include one). Under the "user"
mode (root without bubblewrap, e.g. a Gradescope container that forbids namespaces) the
program runs as an unprivileged user who can read every world-readable file, so Sandbox
protect()s these: owner root, mode 0700 (0600 for a file). That is a lasting change to the
checkout's modes, made only in that mode; root (the grader) still reads them.

The reference's prebuilt objects are here too: the link step reads copies of them, made in
the scratch for that step only (submission_build.py). Not here: the framework and its library
(the sandbox reads a copy, staging.py), the submission's own folder (copied into the scratch
by the grader first).
"""
from __future__ import annotations

import pathlib


def private_paths(toolchain: dict, manifest) -> list[pathlib.Path]:
    """The reference images (visible and hidden), the manifest and its include, the reference
    solution's sources and objects, the grader and its tests (tests/), and the reference's own
    programs (build/bin: trace-reference would render a perfect image for a submission that ran it)."""
    source = pathlib.Path(toolchain["sourceDir"])
    paths = [manifest.path, manifest.directory / "references", pathlib.Path(toolchain["referenceDir"]),
             source / "tests", pathlib.Path(toolchain["traceReference"]).parent]
    if manifest.hidden_dir:  # the hidden test cases' file and their references
        paths.append(manifest.hidden_dir)
    for key in ("referenceObjects", "referenceTwoCallObjects"):  # each object library's folder (*.dir)
        for listed in pathlib.Path(toolchain[key]).read_text().split() if key in toolchain else []:
            path = pathlib.Path(listed)
            paths += [folder for folder in path.parents if folder.name.endswith(".dir")][-1:]
    # One per tree: a hidden folder covers what lies below it (and bwrap, having made it an
    # empty read-only tmpfs, could not make a mount point below it).
    paths = {p.resolve() for p in paths if p.exists()}
    return sorted(p for p in paths if not any(q in p.parents for q in paths))
