#!/usr/bin/env python3
"""Taking a hostile submission folder's files (submission_files.py): no build, no render.

Every folder here once crashed or stalled a grading: a name that is not UTF-8 ended it with
UnicodeEncodeError, 1,200 nested folders with RecursionError. Each test asserts what a
correct grader does: the student files are taken, everything else is listed by a name that
JSON, HTML and a terminal accept, and the walk ends quickly however large the tree.

    python3 test_submission_files.py --work DIR
"""
import argparse
import html
import json
import os
import pathlib
import subprocess
import sys
import time
import unittest

import project_paths  # noqa: E402  (puts the grader and casework on sys.path)
import submission_files  # noqa: E402
from submission_build import StudentFiles  # noqa: E402

WORK = None
STUDENT = StudentFiles.read(project_paths.ROOT / "skeleton")


def fresh(name: str) -> pathlib.Path:
    folder = WORK / name
    if folder.exists():  # rm, not shutil.rmtree: Python's own removal recurses (the deep test)
        subprocess.run(["rm", "-rf", str(folder)], check=True)
    folder.mkdir(parents=True)
    return folder


def collect(submission: pathlib.Path):
    destination = submission.parent / (submission.name + "-taken")
    if destination.exists():
        subprocess.run(["rm", "-rf", str(destination)], check=True)
    return submission_files.collect_submission(submission, STUDENT, destination)


def assert_writable_everywhere(test: unittest.TestCase, lines: list):
    """What the grader writes: results.json (UTF-8, strict), report.html, the terminal."""
    for line in lines:
        line.encode("utf-8")  # raises on a lone surrogate
        test.assertNotIn("\n", line)
        test.assertTrue(line.isprintable(), repr(line))
    json.dumps(lines, ensure_ascii=False).encode("utf-8")
    html.escape(" ".join(lines)).encode("utf-8")


class NameTests(unittest.TestCase):
    def test_names_that_are_not_utf8_newlines_and_markup_are_listed_printably(self):
        submission = fresh("names")
        (submission / "sampling.cpp").write_text("// a student file\n")
        for raw in (b"notes-\xff\xfe.txt", b"two\nlines.txt", b"<script>alert(1)<.script>.txt", b"esc\x1b[31m.txt"):
            (submission / os.fsdecode(raw)).write_bytes(b"x")
        taken, missing, ignored = collect(submission)
        self.assertEqual(taken, ["sampling.cpp"])
        self.assertNotIn("sampling.cpp", missing)
        assert_writable_everywhere(self, ignored)
        listed = " ".join(ignored)
        self.assertIn("notes-\\xff\\xfe.txt", listed)
        self.assertIn("two\\nlines.txt", listed)
        self.assertIn("<script>", listed)  # as text; the report escapes it (html.escape)

    def test_a_student_file_name_with_a_stray_byte_is_not_taken(self):
        submission = fresh("near-names")
        (submission / os.fsdecode(b"sampling.cpp\xff")).write_text("// not quite\n")
        taken, missing, _ = collect(submission)
        self.assertEqual(taken, [])
        self.assertIn("sampling.cpp", missing)


class TreeTests(unittest.TestCase):
    def test_twelve_hundred_nested_folders_are_walked_without_recursion(self):
        submission = fresh("deep")
        (submission / "optics.cpp").write_text("// a student file\n")
        # Built with relative mkdirs: the absolute path would pass PATH_MAX.
        cwd = os.getcwd()
        try:
            os.chdir(submission)
            for _ in range(1200):
                os.mkdir("d")
                os.chdir("d")
            pathlib.Path("deep-note.txt").write_text("x")
        finally:
            os.chdir(cwd)
        start = time.monotonic()
        taken, _, ignored = collect(submission)
        self.assertEqual(taken, ["optics.cpp"])
        self.assertLess(time.monotonic() - start, 30)
        assert_writable_everywhere(self, ignored)

    def test_a_huge_tree_is_cut_short_and_said_so(self):
        submission = fresh("wide")
        (submission / "lights.h").write_text("// a student file\n")
        for i in range(submission_files.MAX_WALKED + 50):
            (submission / f"f{i:05d}").touch()
        taken, _, ignored = collect(submission)
        self.assertEqual(taken, ["lights.h"])
        self.assertLessEqual(len(ignored), submission_files.MAX_LISTED + 3)
        self.assertTrue(any("and" in line and "more" in line for line in ignored), ignored)
        self.assertTrue(any("rest was not looked at" in line for line in ignored), ignored)

    def test_student_files_in_a_sub_folder_get_a_hint(self):
        submission = fresh("zipped-folder")
        (submission / "my-work").mkdir()
        (submission / "my-work" / "sampling.cpp").write_text("// a student file\n")
        taken, missing, ignored = collect(submission)
        self.assertEqual(taken, [])
        self.assertIn("sampling.cpp", missing)
        self.assertTrue(any("top level" in line and "my-work/sampling.cpp" in line for line in ignored), ignored)


class SpecialFileTests(unittest.TestCase):
    def test_links_fifos_and_large_files_are_never_read(self):
        submission = fresh("special")
        outside = WORK / "outside-secret.txt"
        outside.write_text("secret")
        (submission / "sampling.cpp").symlink_to(outside)
        os.mkfifo(submission / "optics.cpp")  # reading it would block the grading forever
        (submission / "lights.cpp").write_bytes(b"x" * (submission_files.MAX_FILE_BYTES + 1))
        (submission / "loop").symlink_to(submission)  # a link to a folder is not followed
        taken, missing, ignored = collect(submission)
        self.assertEqual(taken, [])
        for f in ("sampling.cpp", "optics.cpp", "lights.cpp"):
            self.assertIn(f, missing)
        listed = " ".join(ignored)
        self.assertIn("sampling.cpp (a link)", listed)
        self.assertIn("optics.cpp (not a regular file)", listed)
        self.assertIn("lights.cpp (larger than 1 MiB)", listed)
        self.assertIn("loop (a link)", listed)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--work", type=pathlib.Path, required=True)
    arguments, rest = parser.parse_known_args()
    WORK = arguments.work.resolve()
    WORK.mkdir(parents=True, exist_ok=True)
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
