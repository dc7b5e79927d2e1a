# caustic: the framework and skeleton (skeleton/), the reference solution (reference/),
# the tests and autograder (tests/).
cmake_minimum_required(VERSION 3.25)
project(caustic VERSION 0.1 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

add_subdirectory(skeleton)
caustic_add_solution(NAME reference DIR "${CMAKE_CURRENT_SOURCE_DIR}/reference" EXECUTABLE trace-reference)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
