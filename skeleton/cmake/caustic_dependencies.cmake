# Every dependency comes from the platform's own packages (.ci/install-dependencies.sh in the
# course repository); nothing is downloaded at build time. The versions accepted are those
# of Debian 12 and 13 and Ubuntu 22.04 and 24.04.
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(glm REQUIRED)
find_package(PNG REQUIRED)
find_package(nanoflann REQUIRED)
find_package(nlohmann_json 3.10.5 REQUIRED)
find_package(Threads REQUIRED)

# GLM: its package config names the target glm::glm in most versions, plain glm in some
# (and in some only the include directory).
if(NOT TARGET glm::glm)
  if(TARGET glm)
    add_library(glm::glm ALIAS glm)
  else()
    add_library(glm::glm INTERFACE IMPORTED)
    set_target_properties(glm::glm PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${GLM_INCLUDE_DIRS}")
  endif()
endif()

# OpenEXR 3 (Debian 12 and 13, Ubuntu 24.04: OpenEXR::OpenEXR, with Imath::Imath) or 2.5
# (Ubuntu 22.04: OpenEXR::IlmImf, with IlmBase's Imath). The code includes <ImfHeader.h>
# and friends without a directory, which both majors' include paths allow.
find_package(OpenEXR REQUIRED)
if(OpenEXR_VERSION VERSION_LESS 2.5)
  message(FATAL_ERROR "caustic needs OpenEXR 2.5 or newer; found ${OpenEXR_VERSION}")
endif()
if(TARGET OpenEXR::OpenEXR)
  set(CAUSTIC_OPENEXR OpenEXR::OpenEXR)
else()
  set(CAUSTIC_OPENEXR OpenEXR::IlmImf)
endif()

# Catch2 2.13 or 3.x, for the tests (skeleton/tests/support/catch.h bridges the two).
# caustic_find_catch2(REQUIRED) or caustic_find_catch2(QUIET); sets Catch2_FOUND and
# CAUSTIC_CATCH2_NO_MATCH_FAILS, the option that makes a test spec matching no test case
# fail (a renamed test must not pass by running nothing): --warn NoTests in Catch2 2,
# --warn UnmatchedTestSpec in 3.
macro(caustic_find_catch2 mode)
  find_package(Catch2 ${mode})
  if(Catch2_FOUND AND Catch2_VERSION VERSION_LESS 2.13)
    if("${mode}" STREQUAL "REQUIRED")
      message(FATAL_ERROR "caustic's tests need Catch2 2.13 or 3.x; found ${Catch2_VERSION}")
    endif()
    set(Catch2_FOUND FALSE)
  endif()
  if(Catch2_VERSION VERSION_LESS 3)
    set(CAUSTIC_CATCH2_NO_MATCH_FAILS --warn NoTests)
  else()
    set(CAUSTIC_CATCH2_NO_MATCH_FAILS --warn UnmatchedTestSpec)
  endif()
endmacro()

# C++20 turns on CMake's module scanning (3.28 and newer: policy CMP0155) for every source;
# no source here is a module, and the scan is one more compiler run per file.
set(CMAKE_CXX_SCAN_FOR_MODULES OFF)

if(NOT TARGET caustic_warnings)
  add_library(caustic_warnings INTERFACE)
  target_compile_options(caustic_warnings INTERFACE -Wall -Wextra -Wpedantic)
  # sqrt and friends without errno bookkeeping: the same results, fewer branches.
  target_compile_options(caustic_warnings INTERFACE -fno-math-errno)
  target_compile_features(caustic_warnings INTERFACE cxx_std_20)
endif()
