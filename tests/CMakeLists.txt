# Tests. Every Catch2 TEST_CASE is its own ctest entry; each program carries the labels of
# what it tests, so that `ctest -L unit` is the quick loop:
#   unit         fast, exact checks                      (framework + solution)
#   statistical  Monte Carlo checks at a stated alpha    (solution)
#   determinism  bit-identical renders across threads    (solution)
#   skeleton     what students receive (tests/skeleton/; its slow standalone build also `slow`)
#   validation   opt-in: against Mitsuba 3 (not run by default; see validation/README.md)
#   benchmark    opt-in: speed and error (not run by default)
#   stability    scenes built to break one method each (stability/)
caustic_find_catch2(REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
include(Catch)

set(caustic_solution_tests "${PROJECT_SOURCE_DIR}/skeleton/tests")
add_library(caustic_test_main OBJECT "${caustic_solution_tests}/support/catch_main.cpp")
target_link_libraries(caustic_test_main PUBLIC Catch2::Catch2)

# caustic_add_test_program(<name> LABELS <labels...> SOLUTION <solution> SOURCES <files...>)
function(caustic_add_test_program name)
  cmake_parse_arguments(ARG "" "SOLUTION" "LABELS;SOURCES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE caustic_test_main ${ARG_SOLUTION}-objects Boost::headers)
  target_compile_definitions(${name} PRIVATE CAUSTIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
  catch_discover_tests(${name}
    TEST_PREFIX "${name}: "
    EXTRA_ARGS ${CAUSTIC_CATCH2_NO_MATCH_FAILS}
    WORKING_DIRECTORY "${CMAKE_BINARY_DIR}/tests"
    PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

caustic_add_test_program(framework-unit SOLUTION reference LABELS unit SOURCES
  framework/test_scene_parser.cpp
  framework/test_scene_parser_errors.cpp
  framework/test_primitives.cpp
  framework/test_random.cpp
  framework/test_film_and_images.cpp
  framework/test_photon_map.cpp
  framework/test_camera.cpp
  framework/test_output_files.cpp
  framework/test_render_loop.cpp
  framework/test_scene_checks.cpp)

# The solution's tests, here for the reference; the grader builds them for submissions.
caustic_add_test_program(reference-unit SOLUTION reference LABELS unit SOURCES
  ${caustic_solution_tests}/tasks/test_optics.cpp)
caustic_add_test_program(reference-statistical SOLUTION reference LABELS statistical SOURCES
  ${caustic_solution_tests}/tasks/test_sampling.cpp
  ${caustic_solution_tests}/tasks/test_analytic_scenes.cpp
  ${caustic_solution_tests}/tasks/test_check_scenes.cpp
  ${caustic_solution_tests}/tasks/test_photon_mapping.cpp
  ${caustic_solution_tests}/tasks/test_photon_views.cpp
  ${caustic_solution_tests}/tasks/test_photon_consistency.cpp)
caustic_add_test_program(reference-determinism SOLUTION reference LABELS determinism SOURCES
  ${caustic_solution_tests}/tasks/test_determinism.cpp)

# Benchmark tools (built always; the benchmark itself is opt-in, see benchmark/README.md).
add_executable(image-error benchmark/image_error.cpp)
target_link_libraries(image-error PRIVATE caustic_core)
set_target_properties(image-error PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
add_executable(ratio-map benchmark/ratio_map.cpp)
target_link_libraries(ratio-map PRIVATE reference-objects)
set_target_properties(ratio-map PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

# The grader (tests/grader/): build/bin/grade.
include(grader/grader.cmake)
add_subdirectory(grader)  # the grader's tests (tests/grader/CMakeLists.txt)
add_subdirectory(mutants)  # planted bugs it must fail and blame right (tests/mutants/)

# The skeleton students receive: drift from the reference, untouched runs, bit-identity.
add_subdirectory(skeleton)

# The trace programs at the edges: outputs, signals, numbers, warnings, the command line.
add_subdirectory(cli)

# Where each method fails: NaN/Inf, fireflies, missing light, leaks (label `stability`).
add_subdirectory(stability)
# Charts and handout figures (opt-in target `figures`), the BVH benchmark, the figure-link test.
include(benchmark/figures.cmake)

# Opt-in: the README's commands in fresh Debian chroots, and the assembled Ubuntu sets.
add_subdirectory(platforms)

# ---- Opt-in: validation against Mitsuba 3 (tests/validation/README.md) -------------------
# cmake --preset default -DCAUSTIC_VALIDATION=ON && ctest --preset default -L validation
# Needs Debian's libllvm19 and PyPI (a venv in the build tree); about 10 minutes.
option(CAUSTIC_VALIDATION "Register the Mitsuba 3 validation tests (opt-in, slow, needs PyPI)" OFF)
if(CAUSTIC_VALIDATION)
  add_test(NAME "validation: converged cornell-spheres matches Mitsuba 3 block by block"
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/validation/run_validation.sh"
            "${CMAKE_BINARY_DIR}/validation-venv" "${CMAKE_BINARY_DIR}/validation"
            "${CMAKE_BINARY_DIR}/validation/caustic.exr"
            -- $<TARGET_FILE:trace-reference>
               "${PROJECT_SOURCE_DIR}/assignments/monte-carlo/scenes/cornell-spheres.ray"
               -o "${CMAKE_BINARY_DIR}/validation/caustic.exr" --spp 4096 --seed 1 -q)
  add_test(NAME "validation: the block comparison fails a 2% brighter image and passes a second render"
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/validation/run_validation.sh" --self-test
            "${CMAKE_BINARY_DIR}/validation-venv" "${CMAKE_BINARY_DIR}/validation")
  set_tests_properties("validation: converged cornell-spheres matches Mitsuba 3 block by block"
                       "validation: the block comparison fails a 2% brighter image and passes a second render"
                       PROPERTIES LABELS validation TIMEOUT 1800)
endif()

# ---- Opt-in: benchmarks (tests/benchmark/README.md) --------------------------------------
# cmake --build --preset default --target benchmark-path   (or benchmark-photon)

if(Python3_FOUND)
  add_custom_target(benchmark-path
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/benchmark/path_benchmark.py"
            --bin "${CMAKE_BINARY_DIR}/bin" --source "${PROJECT_SOURCE_DIR}"
            --reference "${PROJECT_SOURCE_DIR}/assignments/monte-carlo/references/cornell-spheres.path.exr"
    DEPENDS trace-reference image-error USES_TERMINAL
    COMMENT "Path-tracing speed and error on cornell-spheres")
  add_custom_target(benchmark-photon
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/benchmark/photon_benchmark.py"
            --bin "${CMAKE_BINARY_DIR}/bin" --source "${PROJECT_SOURCE_DIR}"
            --reference "${PROJECT_SOURCE_DIR}/assignments/monte-carlo/references/cornell-spheres.path.exr"
    DEPENDS trace-reference image-error photon-map-benchmark USES_TERMINAL
    COMMENT "Photon-mapping speed and error on cornell-spheres, against path tracing at equal time")
endif()

# ---- Instructors: regenerate the converged reference images (about 5 minutes) ------------
add_custom_target(reference-images
  COMMAND $<TARGET_FILE:trace-reference> "${PROJECT_SOURCE_DIR}/assignments/monte-carlo/scenes/cornell-spheres.ray"
          -o "${PROJECT_SOURCE_DIR}/assignments/monte-carlo/references/cornell-spheres.path.exr"
          --spp 16384 --seed 777001
  DEPENDS trace-reference USES_TERMINAL
  COMMENT "Rendering the converged path-traced reference of cornell-spheres")

add_executable(photon-map-benchmark benchmark/photon_map_benchmark.cpp)
target_link_libraries(photon-map-benchmark PRIVATE reference-objects Boost::headers)
# Boost 1.74's Geometry (Debian 12, Ubuntu 22.04) includes Boost's own deprecated
# boost/detail/no_exceptions_support.hpp, which prints a "#pragma message" note in every build;
# BOOST_ALLOW_DEPRECATED_HEADERS is Boost's switch for that note alone (later Boosts need none).
target_compile_definitions(photon-map-benchmark PRIVATE CAUSTIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                        BOOST_ALLOW_DEPRECATED_HEADERS)
set_target_properties(photon-map-benchmark PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

# ---- Style: every C++ file follows the checked-in .clang-format -------------------------
# With the pinned clang-format that .ci/install-dependencies.sh puts in .tools/ (another
# major formats some lines differently); without it the test is skipped and says so.
file(GLOB_RECURSE caustic_cxx_files CONFIGURE_DEPENDS
  "${PROJECT_SOURCE_DIR}/skeleton/*.cpp" "${PROJECT_SOURCE_DIR}/skeleton/*.h"
  "${PROJECT_SOURCE_DIR}/reference/*.cpp" "${PROJECT_SOURCE_DIR}/reference/*.h"
  "${PROJECT_SOURCE_DIR}/tests/*.cpp" "${PROJECT_SOURCE_DIR}/tests/*.h")
add_test(NAME "style: every C++ file is formatted by the checked-in .clang-format"
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/tools/check_format.py" --root "${PROJECT_SOURCE_DIR}"
          ${caustic_cxx_files}
  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
set_tests_properties("style: every C++ file is formatted by the checked-in .clang-format" PROPERTIES
  LABELS unit SKIP_RETURN_CODE 77)

# ---- Docs: the TA handbook (INSTRUCTOR-NOTES.md) names only what exists ------------------
# Its commands are read, not run (most of them build, grade or render for minutes): every
# path, grade option, CMake target, script option, preset, label and ctest pattern they use
# must exist, so that a renamed option or file fails here rather than in a TA's hands. The
# second entry plants one mistake of each kind, so that a check that sees nothing fails too.
set(name "docs: every command of the TA handbook names files, options and targets that exist")
add_test(NAME "${name}"
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/tools/check_handbook_commands.py"
          --root "${PROJECT_SOURCE_DIR}")
set_tests_properties("${name}" PROPERTIES LABELS unit)
set(name "docs: the handbook check reports a misspelt option, path, target, preset, label and test name")
add_test(NAME "${name}"
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/tools/check_handbook_commands.py"
          --root "${PROJECT_SOURCE_DIR}" --self-test)
set_tests_properties("${name}" PROPERTIES LABELS unit)

# ---- Fairness to both fixes of A1.2 -------------------------------------------------------
# An alternative correct solution that keeps the original two-call Light interface (fix (a),
# thread_local light point) must pass the same statistical and determinism tests.
caustic_add_solution(NAME two-call-lights DIR "${CMAKE_CURRENT_SOURCE_DIR}/alternatives/two-call-lights"
                     EXECUTABLE trace-two-call-lights FALLBACK "${PROJECT_SOURCE_DIR}/reference")
add_test(NAME "alternatives: the two-call solution differs from what it copies only in its A1.2 fix"
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/tools/check_alternative_copies.py"
          --root "${PROJECT_SOURCE_DIR}")
set_tests_properties("alternatives: the two-call solution differs from what it copies only in its A1.2 fix"
                     PROPERTIES LABELS unit)
caustic_add_test_program(alternative-two-call-lights SOLUTION two-call-lights LABELS statistical SOURCES
  ${caustic_solution_tests}/tasks/test_sampling.cpp
  ${caustic_solution_tests}/tasks/test_analytic_scenes.cpp
  ${caustic_solution_tests}/tasks/test_check_scenes.cpp
  ${caustic_solution_tests}/tasks/test_determinism.cpp)
