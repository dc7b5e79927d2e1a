# Tests of the grader (tests/grader/), labels `unit;grader`. Python's unittest, not pytest
# (Debian's python3 has no pytest). Each block belongs to one part of the grader.

# ---- Sandbox (sandbox.py, issue 8): every build and run of submission code isolated -----
# One entry per isolation mode; a mode this machine lacks (bubblewrap in a container that
# forbids namespaces, the unprivileged user when not root) is reported as skipped.
foreach(mode Bubblewrap User LimitsOnly Cgroup Describe)
  set(name "grader: sandbox contains misbehaving programs (${mode}Tests)")
  add_test(NAME "${name}"
    COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_sandbox.py"
            --work "${CMAKE_CURRENT_BINARY_DIR}/sandbox" ${mode}Tests)
  set_tests_properties("${name}" PROPERTIES LABELS "unit;grader" SKIP_RETURN_CODE 77 TIMEOUT 120)
endforeach()
# The bad submissions (fixtures/bad-submissions/): small edits of the reference, made whole.
add_test(NAME "grader: bad-submission fixtures are one-problem edits of the reference"
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_bad_submissions.py"
          --work "${CMAKE_CURRENT_BINARY_DIR}/fixtures")
set_tests_properties("grader: bad-submission fixtures are one-problem edits of the reference"
                     PROPERTIES LABELS "unit;grader")
# Taking a submission's files: names that are not UTF-8, newlines, markup, 1,200 nested
# folders, 20,000 files, links and FIFOs (submission_files.py; no build).
set(name "grader: a submission folder of any names, depth and size gives up its student files")
add_test(NAME "${name}"
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_submission_files.py"
          --work "${CMAKE_CURRENT_BINARY_DIR}/submission-files")
set_tests_properties("${name}" PROPERTIES LABELS "unit;grader" TIMEOUT 120)
# compare-images reads a submission's image within bounds: a header declaring 16384 x 16384
# pixels in 40 channels is refused on its size; memory, CPU and wall limits refuse the rest.
set(name "grader: compare-images refuses a hostile image header and runs under limits")
add_test(NAME "${name}"
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_compare_limits.py"
          --work "${CMAKE_CURRENT_BINARY_DIR}/compare-limits" --build "${CMAKE_BINARY_DIR}")
set_tests_properties("${name}" PROPERTIES LABELS "unit;grader" TIMEOUT 120)
# Hidden means hidden: no render, reference or name of a hidden or later case, or of a private
# variant, in the student copy.
set(name "grader: nothing of a hidden or after-due-date case or private variant is in the student copy")
add_test(NAME "${name}" COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_hidden_cases.py")
set_tests_properties("${name}" PROPERTIES LABELS "unit;grader")
# Gradescope (tests/gradescope/): the autograder zip, and the layout run under a temporary
# root. The layout test uses this build (no second build) and skips until grade can grade.
set(gradescope "${PROJECT_SOURCE_DIR}/tests/gradescope")
add_test(NAME "gradescope: the autograder zip holds what setup.sh needs and nothing of build/"
  COMMAND Python3::Interpreter "${gradescope}/test_gradescope.py" --work "${CMAKE_CURRENT_BINARY_DIR}/gradescope"
          ZipTests)
set_tests_properties("gradescope: the autograder zip holds what setup.sh needs and nothing of build/"
                     PROPERTIES LABELS "unit;grader")
add_test(NAME "gradescope: setup.sh and run_autograder grade the reference and a broken submission"
  COMMAND Python3::Interpreter "${gradescope}/test_gradescope.py" --work "${CMAKE_CURRENT_BINARY_DIR}/gradescope"
          --build "${CMAKE_BINARY_DIR}" LayoutTests)
set_tests_properties("gradescope: setup.sh and run_autograder grade the reference and a broken submission"
                     PROPERTIES LABELS "grader" SKIP_RETURN_CODE 77 TIMEOUT 1800)
add_custom_target(gradescope-zip
  COMMAND Python3::Interpreter "${gradescope}/tools/make_gradescope_zip.py"
          --out "${CMAKE_BINARY_DIR}/gradescope/autograder.zip"
  COMMENT "The Gradescope autograder zip: build/gradescope/autograder.zip" VERBATIM)
# Opt-in: `grade --batch --jobs 2` over every bad submission plus the reference (39 minutes
# on 2 shared cores, tests/docs/hostile-submissions.md; it prints the wall seconds and the
# grader's peak memory):
# cmake --preset default -DCAUSTIC_GRADER_BATCH=ON && ctest --preset default -L grader-batch
option(CAUSTIC_GRADER_BATCH "Register the batch of every bad submission as a ctest entry (label grader-batch)" OFF)
if(CAUSTIC_GRADER_BATCH)
  set(name "grader: a batch of every bad submission and the reference grades each, the reference at full marks")
  add_test(NAME "${name}"
    COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_hostile_batch.py"
            --build "${CMAKE_BINARY_DIR}" --work "${CMAKE_CURRENT_BINARY_DIR}/hostile" --jobs 2)
  set_tests_properties("${name}" PROPERTIES LABELS "grader-batch" TIMEOUT 7200)
  # Three graders at once (two in the user mode, a batch of two), one submission hostile:
  # the correct ones must score as alone (about 8 minutes on 2 cores).
  set(name "grader: gradings at once beside a busy hostile one each score as alone")
  add_test(NAME "${name}"
    COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_concurrent_gradings.py"
            --build "${CMAKE_BINARY_DIR}" --work "${CMAKE_CURRENT_BINARY_DIR}/concurrent")
  set_tests_properties("${name}" PROPERTIES LABELS "grader-batch" SKIP_RETURN_CODE 77 TIMEOUT 3600)
endif()
# ---- end of the sandbox's block ----------------------------------------------------------

# ---- The grader (grade.py, issue 7): fair to the reference, "not implemented" for the ------
# skeleton, stale references refused, results that survive a kill, batches, self-check agreement,
# unit-test cases that blame their own task, a submission that cannot read the grader's files
# in any isolation mode (IsolationTests).
foreach(suite ReferenceTests SkeletonTests StaleReferenceTests RobustnessTests UnitTestCaseTests
              IsolationTests)
  set(name "grader: ${suite}")
  add_test(NAME "${name}"
    COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_grading.py"
            --build "${CMAKE_BINARY_DIR}" --work "${CMAKE_CURRENT_BINARY_DIR}/grading" ${suite})
  set_tests_properties("${name}" PROPERTIES LABELS "grader" TIMEOUT 1800)
endforeach()
# ---- end of the grader's block -----------------------------------------------------------

# ---- Opt-in: the report in a real browser (needs Debian's chromium) -----------------------
add_test(NAME "grader: report.html loads every picture and shows every case in headless Chromium"
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_report_browser.py"
          --build "${CMAKE_BINARY_DIR}" --work "${CMAKE_CURRENT_BINARY_DIR}/browser")
set_tests_properties("grader: report.html loads every picture and shows every case in headless Chromium"
                     PROPERTIES LABELS "grader;browser" SKIP_RETURN_CODE 77 TIMEOUT 900)

# Fairness to both fixes of A1.2: the two-call solution (fix (a)) earns A1.2, A1.3 and A1 end to end.
add_test(NAME "grader: a fix-(a) submission (two-call lights) earns every point of A1.2, A1.3 and A1 end to end"
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_two_call_fix.py"
          --build "${CMAKE_BINARY_DIR}" --work "${CMAKE_CURRENT_BINARY_DIR}/grading")
set_tests_properties("grader: a fix-(a) submission (two-call lights) earns every point of A1.2, A1.3 and A1 end to end"
                     PROPERTIES LABELS "grader" TIMEOUT 1800)

# A rejected case is rendered again and fails only if the second render confirms it: the
# verdict's steps with stand-in renders (no build, no render).
add_test(NAME "grader: a rejected case fails only when a second render with fresh seeds confirms it"
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_confirmation.py")
set_tests_properties("grader: a rejected case fails only when a second render with fresh seeds confirms it"
                     PROPERTIES LABELS "unit;grader")
# A case whose program holds the reference's code shows only its verdict, in the grader's
# words, and none of its pictures (sealed_cases.py; no build, no render).
set(name "grader: a case run beside the reference's code shows its verdict and nothing the program made")
add_test(NAME "${name}" COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_sealed_cases.py")
set_tests_properties("${name}" PROPERTIES LABELS "unit;grader")
# What a submission's build reads, copied where the sandbox can read it (staging.py): a
# checkout in a 0700 home, made with umask 077.
add_test(NAME "grader: the build's copy of the framework is complete and readable from a checkout in a 0700 home"
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_staging.py" --work "${CMAKE_CURRENT_BINARY_DIR}/staging")
set_tests_properties("grader: the build's copy of the framework is complete and readable from a checkout in a 0700 home"
                     PROPERTIES LABELS "unit;grader")
# Render threads and compile jobs from the container's CPU quota (cpu_quota.py), against fake cgroup files.
add_test(NAME "grader: render threads follow the container's CPU quota (cgroup v1 and v2), not the host's cores"
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_cpu_quota.py" --work "${CMAKE_CURRENT_BINARY_DIR}/cpu-quota")
set_tests_properties("grader: render threads follow the container's CPU quota (cgroup v1 and v2), not the host's cores"
                     PROPERTIES LABELS "unit;grader")
# The manifest (one task per student file, views, unknown keys), the end-to-end cases' blame hint, and
# what a student sees of hidden cases in Gradescope mode: no build, no render.
add_test(NAME "grader: the manifest (a task a file, views, misspelt keys refused) and hints and a score line that show no hidden outcome"
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_manifest.py")
set_tests_properties("grader: the manifest (a task a file, views, misspelt keys refused) and hints and a score line that show no hidden outcome"
                     PROPERTIES LABELS "unit;grader")
# The unit-test cases' verdicts from Catch2's XML report: real reports of Catch2 2 and 3.
add_test(NAME "grader: Catch2 2 and 3 XML reports give the same verdicts and messages"
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_catch2_reports.py")
set_tests_properties("grader: Catch2 2 and 3 XML reports give the same verdicts and messages"
                     PROPERTIES LABELS "unit;grader")
# The sealed build (submission_build.py): the project compiles no reference source, the layout
# comparison pairs what fits (both unit), and live builds: an .incbin of the reference's objects
# finds none, a lights.h that moves a member is graded with its own files and told why.
foreach(suite ProjectTests PairingTests LiveTests)
  set(name "grader: the reference is linked, never compiled with or in view of a submission (${suite})")
  add_test(NAME "${name}"
    COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_sealed_build.py"
            --build "${CMAKE_BINARY_DIR}" --work "${CMAKE_CURRENT_BINARY_DIR}/sealed" ${suite})
  set_tests_properties("${name}" PROPERTIES LABELS "grader" TIMEOUT 1200)
endforeach()
set_tests_properties("grader: the reference is linked, never compiled with or in view of a submission (ProjectTests)"
                     "grader: the reference is linked, never compiled with or in view of a submission (PairingTests)"
                     PROPERTIES LABELS "unit;grader" TIMEOUT 60)
# A batch row of an interrupted grading: no score, NOT COMPLETE, the batch exits 3; a batch told
# to stop passes it on to its gradings and starts no other (stand-in gradings, 2 s).
set(name "grader: a batch records an interrupted or stopped grading as not complete, never as a score")
add_test(NAME "${name}" COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_batch_rows.py")
set_tests_properties("${name}" PROPERTIES LABELS "unit;grader")
# The fairness study resumes only rows of the render each case is judged on now (hand-written rows).
set(name "grader: the fairness study resumes a run only with rows of the renders its cases are judged on now")
add_test(NAME "${name}" COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_fairness_resume.py")
set_tests_properties("${name}" PROPERTIES LABELS "unit;grader")
