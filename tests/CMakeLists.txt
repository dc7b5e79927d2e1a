# Tests. Every Catch2 TEST_CASE is its own ctest entry; each program carries the labels of
# what it tests, so that `ctest -L unit` is the quick loop:
#   unit         fast, exact checks                      (framework + solution)
#   statistical  Monte Carlo checks at a stated alpha    (solution)
#   determinism  bit-identical renders across threads    (solution)
#   skeleton     what students receive (tests/skeleton/; its slow standalone build also `slow`)
#   validation   opt-in: against Mitsuba 3 (not run by default; see validation/README.md)
#   benchmark    opt-in: speed and error (not run by default)
find_package(Catch2 2 REQUIRED)
find_package(Boost 1.81 REQUIRED)
include(Catch)

add_library(caustic_test_main OBJECT support/catch_main.cpp)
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
    EXTRA_ARGS --warn NoTests
    WORKING_DIRECTORY "${CMAKE_BINARY_DIR}/tests"
    PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

caustic_add_test_program(framework-unit SOLUTION reference LABELS unit SOURCES
  framework/test_scene_parser.cpp
  framework/test_scene_parser_errors.cpp
  framework/test_primitives.cpp
  framework/test_random.cpp
  framework/test_film_and_images.cpp
  framework/test_photon_map.cpp)

# The solution's tests, here for the reference; the grader builds them for submissions.
caustic_add_test_program(reference-unit SOLUTION reference LABELS unit SOURCES
  solution/test_optics.cpp)
caustic_add_test_program(reference-statistical SOLUTION reference LABELS statistical SOURCES
  solution/test_sampling.cpp
  solution/test_analytic_scenes.cpp
  solution/test_photon_mapping.cpp)
caustic_add_test_program(reference-determinism SOLUTION reference LABELS determinism SOURCES
  solution/test_determinism.cpp)

# Benchmark tools (built always; the benchmark itself is opt-in, see benchmark/README.md).
add_executable(image-error benchmark/image_error.cpp)
target_link_libraries(image-error PRIVATE caustic_core)
set_target_properties(image-error PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

# The skeleton students receive: drift from the reference, untouched runs, bit-identity.
add_subdirectory(skeleton)
