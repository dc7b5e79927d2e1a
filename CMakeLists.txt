# caustic: the framework and skeleton (skeleton/), the reference solution (reference/),
# the tests and autograder (tests/).
cmake_minimum_required(VERSION 3.22...3.31)
project(caustic VERSION 0.1 LANGUAGES CXX)
set(CMAKE_CXX_SCAN_FOR_MODULES OFF)  # as skeleton/cmake/caustic_dependencies.cmake says why

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

add_subdirectory(skeleton)
caustic_add_solution(NAME reference DIR "${CMAKE_CURRENT_SOURCE_DIR}/reference" EXECUTABLE trace-reference)

# A submission: a directory holding some or all of the student files named in
# skeleton/student-files.txt (the others come from the skeleton), built exactly like the
# skeleton and the reference:
#   cmake --preset default -DCAUSTIC_SUBMISSION=/path/to/dir && cmake --build build
# gives build/bin/trace-submission. Configure with -DCAUSTIC_SUBMISSION= to drop it again.
set(CAUSTIC_SUBMISSION "" CACHE PATH "A directory of student files to build as build/bin/trace-submission")
if(CAUSTIC_SUBMISSION)
  caustic_add_solution(NAME submission DIR "${CAUSTIC_SUBMISSION}" EXECUTABLE trace-submission)
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
