# Tests of the grader (tests/grader/), labels `unit;grader`. Python's unittest, not pytest
# (Debian's python3 has no pytest). Each block belongs to one part of the grader.

# ---- Sandbox (sandbox.py, issue 8): every build and run of submission code isolated -----
# One entry per isolation mode; a mode this machine lacks (bubblewrap in a container that
# forbids namespaces, the unprivileged user when not root) is reported as skipped.
foreach(mode Bubblewrap User LimitsOnly Describe)
  set(name "grader: sandbox contains misbehaving programs (${mode}Tests)")
  add_test(NAME "${name}"
    COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/test_sandbox.py"
            --work "${CMAKE_CURRENT_BINARY_DIR}/sandbox" ${mode}Tests)
  set_tests_properties("${name}" PROPERTIES LABELS "unit;grader" SKIP_RETURN_CODE 77 TIMEOUT 120)
endforeach()
# The bad submissions (fixtures/bad-submissions/): small edits of the reference, made whole.
add_test(NAME "grader: bad-submission fixtures are one-problem edits of the reference"
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/fixtures/test_bad_submissions.py"
          --work "${CMAKE_CURRENT_BINARY_DIR}/fixtures")
set_tests_properties("grader: bad-submission fixtures are one-problem edits of the reference"
                     PROPERTIES LABELS "unit;grader")
# ---- end of the sandbox's block ----------------------------------------------------------
