# Every dependency comes from Debian's packages (see the README's first command); nothing
# is downloaded at build time.
find_package(Boost 1.81 REQUIRED COMPONENTS program_options json)
find_package(glm REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(nanoflann REQUIRED)
find_package(Threads REQUIRED)

if(NOT TARGET caustic_warnings)
  add_library(caustic_warnings INTERFACE)
  target_compile_options(caustic_warnings INTERFACE -Wall -Wextra -Wpedantic)
  # sqrt and friends without errno bookkeeping: the same results, fewer branches.
  target_compile_options(caustic_warnings INTERFACE -fno-math-errno)
  target_compile_features(caustic_warnings INTERFACE cxx_std_20)
endif()
