"""The grading references on disk, and the check that they are the ones the manifest means.

Beside each render's <id>.exr and <id>.stats.json, references.lock.json records the render's
fingerprint (its settings and the scene's bytes) and the SHA-256 of both files
(tests/grader/references.py writes it). A reference that does not match is
refused, with the command that makes a new one.
"""
from __future__ import annotations

import hashlib
import json
import pathlib

LOCK_NAME = "references.lock.json"


class StaleReference(Exception):
    """A reference that does not match the manifest, its scene or its lock."""


def sha256(path: pathlib.Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def read_lock(folder: pathlib.Path) -> dict:
    file = folder / LOCK_NAME
    return json.loads(file.read_text()) if file.is_file() else {}


def files_of(manifest, render) -> tuple[pathlib.Path, pathlib.Path]:
    folder = manifest.reference_dir(render)
    return folder / f"{render.id}.exr", folder / f"{render.id}.stats.json"


def verify(manifest, render, fix: str | None = None) -> dict:
    """The render's lock entry, after checking that its files and settings are current."""
    exr, stats = files_of(manifest, render)
    fix = fix or f"regenerate them: build/bin/grade --regenerate-references --assignment {manifest.directory}"
    entry = read_lock(exr.parent).get(render.id)
    if entry is None or not exr.is_file() or not stats.is_file():
        raise StaleReference(f"the reference of '{render.id}' is missing in {exr.parent}; {fix}")
    if entry["fingerprint"] != render.fingerprint(render.scene.read_text()):
        raise StaleReference(f"the reference of '{render.id}' was rendered with other settings or another version "
                             f"of {render.scene.name}; {fix}")
    for path, key in ((exr, "exrSha256"), (stats, "statsSha256")):
        if sha256(path) != entry[key]:
            raise StaleReference(f"{path} does not match its SHA-256 in {exr.parent / LOCK_NAME} (edited or "
                                 f"corrupted); {fix}")
    return entry

