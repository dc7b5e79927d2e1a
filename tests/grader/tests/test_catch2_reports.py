#!/usr/bin/env python3
"""The grader reads Catch2's XML report alike from Catch2 2 and Catch2 3.

The two majors write different roots (<Catch><Group> in 2, <Catch2TestRun> in 3) and
attributes (3 adds skips=); unit_tests.parse_report keys on what both share (<TestCase
name>, <OverallResult success>, <Expression>, <Info>, <Exception>). The reports in
fixtures/catch2-reports/ are real ones, written by Catch2 2.13.10 (Debian 12) and 3.7.1
(Debian 13) for this program, run as `./t "<spec>" -r xml -o <file>`, the spec escaped as
unit_tests.catch_spec does:

    #define CATCH_CONFIG_RUNNER
    #include "catch.h"  // skeleton/tests/support/catch.h
    int main(int argc, char* argv[]) { return Catch::Session().run(argc, argv); }
    TEST_CASE("A1.1 passes, with [brackets]", "[A1.1][unit]") { CHECK(1 + 1 == 2); CHECK(0.1 + 0.2 == Approx(0.3)); }
    TEST_CASE("A1.1 fails", "[A1.1][unit]") { INFO("the info line"); int x = 3; CHECK(x == 4); ... }
    TEST_CASE("A1.1 throws", "[A1.1]") { throw std::runtime_error("boom"); }
"""
import sys
import unittest

import project_paths  # noqa: E402  (puts the grader and casework on sys.path)
import unit_tests  # noqa: E402

REPORTS = project_paths.FIXTURES / "catch2-reports"
VERSIONS = ("2.13.10", "3.7.1")
EXPECTED = {
    "passes": ("A1.1 passes, with [brackets]", True, []),
    "fails": ("A1.1 fails", False, ["the info line; CHECK(x == 4) with 3 == 4 (t.cpp:5)"]),
    "throws": ("A1.1 throws", False, ["exception: boom"]),
}


class Catch2Reports(unittest.TestCase):
    def test_both_majors_read_alike(self):
        for version in VERSIONS:
            for case, (name, success, messages) in EXPECTED.items():
                with self.subTest(version=version, case=case):
                    data = (REPORTS / f"catch{version}-{case}.xml").read_bytes()
                    self.assertEqual(unit_tests.parse_report(data, name), (success, messages))

    def test_a_report_cut_short_still_gives_what_it_holds(self):
        for version in VERSIONS:
            data = (REPORTS / f"catch{version}-fails.xml").read_bytes()
            cut = data[: data.index(b"</TestCase>")]
            self.assertEqual(unit_tests.parse_report(cut, "A1.1 fails"), (None, []), version)

    def test_another_test_case_is_not_taken_for_the_one_asked(self):
        for version in VERSIONS:
            data = (REPORTS / f"catch{version}-passes.xml").read_bytes()
            self.assertEqual(unit_tests.parse_report(data, "A1.1 fails"), (None, []), version)

    def test_the_spec_escapes_what_catch2_reads_as_syntax(self):
        self.assertEqual(unit_tests.catch_spec("A1.1 passes, with [brackets]"), r"A1.1 passes\, with \[brackets\]")


if __name__ == "__main__":
    unittest.main()
