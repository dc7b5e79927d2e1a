# The skeleton's own tests: that what students receive is the reference with its solutions
# stripped (and that this check catches drift), that it runs untouched, that the reference
# files dropped into it give the reference's images, and that it builds on its own.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(tools "${PROJECT_SOURCE_DIR}/tests/tools")
set(work "${CMAKE_CURRENT_BINARY_DIR}")

add_test(NAME "skeleton: student files match the stripped reference"
  COMMAND Python3::Interpreter "${tools}/strip_solution.py" --check --root "${PROJECT_SOURCE_DIR}")
set_tests_properties("skeleton: student files match the stripped reference" PROPERTIES LABELS "unit;skeleton")

# The same check on a copy with one deliberate drift each (tests/tools/test_strip_solution.py).
execute_process(COMMAND "${Python3_EXECUTABLE}" "${tools}/test_strip_solution.py" --list
  OUTPUT_VARIABLE drift_cases OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${tools}/test_strip_solution.py")
foreach(case IN LISTS drift_cases)
  if(case STREQUAL "unmodified")
    set(name "skeleton: the drift check passes on an unmodified copy")
  else()
    set(name "skeleton: the drift check fails on a copy with ${case}")
  endif()
  add_test(NAME "${name}" COMMAND Python3::Interpreter "${tools}/test_strip_solution.py"
    --case "${case}" --work "${work}/drift" --root "${PROJECT_SOURCE_DIR}")
  set_tests_properties("${name}" PROPERTIES LABELS "unit;skeleton")
endforeach()

# A copy of the skeleton's student files with the reference's copied over them, built as
# any submission is: its images must equal trace-reference's, pixel for pixel.
set(reference_in_skeleton "${CMAKE_BINARY_DIR}/solutions-src/reference-in-skeleton")
caustic_read_student_files(student_files)
foreach(file IN LISTS student_files)
  set(source "${PROJECT_SOURCE_DIR}/skeleton/student/${file}")
  if(EXISTS "${PROJECT_SOURCE_DIR}/reference/${file}")
    set(source "${PROJECT_SOURCE_DIR}/reference/${file}")
  endif()
  configure_file("${source}" "${reference_in_skeleton}/${file}" COPYONLY)
endforeach()
caustic_add_solution(NAME reference-in-skeleton DIR "${reference_in_skeleton}" EXECUTABLE trace-reference-in-skeleton)
set_target_properties(trace-reference-in-skeleton PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")

add_executable(compare_exr_pixels "${tools}/compare_exr_pixels.cpp")
target_link_libraries(compare_exr_pixels PRIVATE caustic_core)
set_target_properties(compare_exr_pixels PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")

file(GLOB scenes CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/assignments/*/scenes/*.ray")
foreach(scene IN LISTS scenes)
  get_filename_component(scene_name "${scene}" NAME)
  set(name "skeleton: trace renders ${scene_name} with no task implemented, and names the missing tasks")
  add_test(NAME "${name}" COMMAND Python3::Interpreter "${tools}/run_skeleton_scene.py"
    --trace $<TARGET_FILE:trace> --scene "${scene}" --out "${work}/untouched"
    --student-files "${PROJECT_SOURCE_DIR}/skeleton/student-files.txt")
  set_tests_properties("${name}" PROPERTIES LABELS "unit;skeleton")

  if(scene_name STREQUAL "cornell-spheres.ray")  # the canonical scene; others may not suit photon mapping
    set(name "skeleton: trace --method photon renders ${scene_name} with no task implemented, and names the missing tasks")
    add_test(NAME "${name}" COMMAND Python3::Interpreter "${tools}/run_skeleton_scene.py" --method photon
      --trace $<TARGET_FILE:trace> --scene "${scene}" --out "${work}/untouched"
      --student-files "${PROJECT_SOURCE_DIR}/skeleton/student-files.txt")
    set_tests_properties("${name}" PROPERTIES LABELS "unit;skeleton")

    set(name "skeleton: the reference files in the skeleton render ${scene_name} bit-identically to trace-reference (--method photon)")
    add_test(NAME "${name}" COMMAND Python3::Interpreter "${tools}/compare_renders.py" --method photon
      --compare $<TARGET_FILE:compare_exr_pixels> --scene "${scene}" --out "${work}/identical"
      $<TARGET_FILE:trace-reference> $<TARGET_FILE:trace-reference-in-skeleton>)
    set_tests_properties("${name}" PROPERTIES LABELS "unit;skeleton")
  endif()

  set(name "skeleton: the reference files in the skeleton render ${scene_name} bit-identically to trace-reference")
  add_test(NAME "${name}" COMMAND Python3::Interpreter "${tools}/compare_renders.py"
    --compare $<TARGET_FILE:compare_exr_pixels> --scene "${scene}" --out "${work}/identical"
    $<TARGET_FILE:trace-reference> $<TARGET_FILE:trace-reference-in-skeleton>)
  set_tests_properties("${name}" PROPERTIES LABELS "unit;skeleton")
endforeach()

# ... and the comparison does see a difference: the untouched skeleton is not the reference.
set(name "skeleton: the pixel comparison tells the untouched skeleton's image from the reference's")
add_test(NAME "${name}" COMMAND Python3::Interpreter "${tools}/compare_renders.py"
  --compare $<TARGET_FILE:compare_exr_pixels> --scene "${PROJECT_SOURCE_DIR}/assignments/monte-carlo/scenes/cornell-spheres.ray"
  --out "${work}/different" $<TARGET_FILE:trace-reference> $<TARGET_FILE:trace>)
set_tests_properties("${name}" PROPERTIES LABELS "unit;skeleton" PASS_REGULAR_EXPRESSION "[0-9]+ values differ")

# A student's copy (skeleton/, assignments/, handouts/) configures, builds without a
# warning, runs the README's render command, and checks itself: its per-task self-tests fail
# as not implemented with the stubs, and all pass with the reference's files dropped in.
# Slow (a few minutes): it compiles the framework and the tests again, and runs them twice.
set(name "skeleton: a student's copy builds on its own without warnings, renders, and its self-tests fail untouched and pass with the reference's files")
add_test(NAME "${name}"
  COMMAND Python3::Interpreter "${tools}/build_skeleton_standalone.py" --root "${PROJECT_SOURCE_DIR}"
    --work "${work}/standalone" --generator "${CMAKE_GENERATOR}")
set_tests_properties("${name}" PROPERTIES LABELS "slow;skeleton" TIMEOUT 1200 FIXTURES_SETUP student_copy)

# Every command of the student-facing docs (skeleton/README.md, handouts/) runs as written in
# that copy (tiny --spp and --width), so the docs cannot drift from the program.
set(name "skeleton: every command in the student's README and handouts runs in a student's copy")
add_test(NAME "${name}"
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/doc_commands.py" --root "${PROJECT_SOURCE_DIR}"
    --copy "${work}/standalone/s")
set_tests_properties("${name}" PROPERTIES LABELS "slow;skeleton" TIMEOUT 900 FIXTURES_REQUIRED student_copy)
