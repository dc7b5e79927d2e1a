# The skeleton: the framework (built once, as caustic_core) and the student's `trace`.
# It builds on its own (cmake -S skeleton -B build) or as part of the whole repository.
cmake_minimum_required(VERSION 3.22...3.31)
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  project(caustic-skeleton LANGUAGES CXX)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release)
  endif()
endif()

include(cmake/caustic_dependencies.cmake)
include(cmake/caustic_solution.cmake)

# Framework files that never call student code.
add_library(caustic_core STATIC
  framework/atomic_file.cpp
  framework/camera.cpp
  framework/cli_options.cpp
  framework/exr_info.cpp
  framework/image_io.cpp
  framework/interruption.cpp
  framework/material_coefficients.cpp
  framework/memory_estimate.cpp
  framework/not_implemented.cpp
  framework/output_files.cpp
  framework/photon_map.cpp
  framework/progress_bar.cpp
  framework/random.cpp
  framework/render_loop.cpp
  framework/scene_parser.cpp
  framework/scene_blocks.cpp
  framework/scene_lexer.cpp
  framework/scene_reader.cpp
  framework/scene_vocabulary.cpp
  framework/terminal_text.cpp)
target_include_directories(caustic_core PUBLIC framework)
target_link_libraries(caustic_core
  PUBLIC glm::glm Threads::Threads caustic_warnings
  PRIVATE Boost::program_options ${CAUSTIC_OPENEXR} PNG::PNG nanoflann::nanoflann)

caustic_add_solution(NAME skeleton DIR "${CMAKE_CURRENT_SOURCE_DIR}/student" EXECUTABLE trace)

# The image statistics and compare-images (shared with the grader).
add_subdirectory(grading)

# A student's copy checks itself: built on its own, and with Catch2 installed, it builds
# the grader's per-task tests against student/ (tests/CMakeLists.txt) and registers them
# with ctest, e.g. `ctest --test-dir build -R A1.4`. Inside the course repository the
# root's tests/ builds the same tests, so they are not registered here a second time.
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  caustic_find_catch2(QUIET)
  if(Catch2_FOUND)
    enable_testing()
    add_subdirectory(tests)
  else()
    message(STATUS "caustic: Catch2 (2.13 or 3.x) not found, so the self-tests are not built (package: catch2)")
  endif()
endif()
