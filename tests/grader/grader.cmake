# The grader: build/bin/grade (tests/grader/grade.py) and what it needs to build
# submissions quickly: the framework library and the reference's objects, compiled once here
# and linked into every submission's programs (tests/grader/submission_build.py).
set(caustic_grading_dir "${CMAKE_BINARY_DIR}/grading")
export(TARGETS caustic_core caustic_warnings NAMESPACE caustic_prebuilt::
       FILE "${caustic_grading_dir}/caustic-core-targets.cmake")
file(GENERATE OUTPUT "${caustic_grading_dir}/reference-objects.txt"
     CONTENT "$<JOIN:$<TARGET_OBJECTS:reference-objects>,\n>\n")
# The reference's direct lighting written for the two-call interface (fix (a) of A1.2), for
# the A1.2 program of a submission that kept that interface: compiled against the
# reference's lights.h like every other reference object (a copy, so that its #include
# "lights.h" does not find the alternative's own header beside it).
configure_file("${PROJECT_SOURCE_DIR}/tests/alternatives/two-call-lights/direct_lighting.cpp"
               "${caustic_grading_dir}/two-call/direct_lighting.cpp" COPYONLY)
add_library(reference-two-call-objects OBJECT "${caustic_grading_dir}/two-call/direct_lighting.cpp")
target_include_directories(reference-two-call-objects PRIVATE "${PROJECT_SOURCE_DIR}/reference")
target_link_libraries(reference-two-call-objects PRIVATE caustic_core caustic_warnings)
file(GENERATE OUTPUT "${caustic_grading_dir}/reference-two-call-objects.txt"
     CONTENT "$<JOIN:$<TARGET_OBJECTS:reference-two-call-objects>,\n>\n")
# How the reference's lights.h and the skeleton's lay out the lights (lights_abi_probe.cpp):
# what a submission's header is compared with before its objects are linked with these.
foreach(side IN ITEMS reference skeleton)
  add_executable(lights-abi-probe-${side} "${CMAKE_CURRENT_LIST_DIR}/lights_abi_probe.cpp")
  target_link_libraries(lights-abi-probe-${side} PRIVATE caustic_core caustic_warnings)
  set_target_properties(lights-abi-probe-${side} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${caustic_grading_dir}")
  add_custom_command(OUTPUT "${caustic_grading_dir}/lights-abi-${side}.txt"
                     COMMAND lights-abi-probe-${side} > "${caustic_grading_dir}/lights-abi-${side}.txt"
                     DEPENDS lights-abi-probe-${side} VERBATIM)
endforeach()
target_include_directories(lights-abi-probe-reference PRIVATE "${PROJECT_SOURCE_DIR}/reference"
                           "${PROJECT_SOURCE_DIR}/skeleton/framework")
target_include_directories(lights-abi-probe-skeleton PRIVATE "${PROJECT_SOURCE_DIR}/skeleton/student"
                           "${PROJECT_SOURCE_DIR}/skeleton/framework")
add_custom_target(lights-abi ALL DEPENDS "${caustic_grading_dir}/lights-abi-reference.txt"
                                         "${caustic_grading_dir}/lights-abi-skeleton.txt")
# The per-task unit tests (skeleton/tests/tasks/, the "unit tests" cases): compiled once
# here against the reference's lights.h, which is what every task group but A1.2 links them
# with (the A1.2 group compiles the test files that include lights.h again, against the
# submission's). They run in the sandbox's scratch folder, so the scenes they read are found
# relative to it (CAUSTIC_SOURCE_DIR "."), where the grader copies them.
file(GLOB caustic_grader_test_sources CONFIGURE_DEPENDS "${caustic_solution_tests}/tasks/*.cpp")
# Their main is the project's own test main (tests/CMakeLists.txt): with Catch2 2 it holds
# the whole of Catch2, the slowest file of the build, so it is compiled once.
add_library(grader-test-objects OBJECT ${caustic_grader_test_sources})
target_link_libraries(grader-test-objects PRIVATE reference-objects Catch2::Catch2 Boost::headers)
target_compile_definitions(grader-test-objects PRIVATE CAUSTIC_SOURCE_DIR=".")
file(GENERATE OUTPUT "${caustic_grading_dir}/test-objects.txt"
     CONTENT "$<JOIN:$<TARGET_OBJECTS:grader-test-objects>;$<TARGET_OBJECTS:caustic_test_main>,\n>\n")
file(GENERATE OUTPUT "${caustic_grading_dir}/toolchain.json" CONTENT "{
  \"sourceDir\": \"${PROJECT_SOURCE_DIR}\",
  \"binaryDir\": \"${CMAKE_BINARY_DIR}\",
  \"skeletonDir\": \"${PROJECT_SOURCE_DIR}/skeleton\",
  \"referenceDir\": \"${PROJECT_SOURCE_DIR}/reference\",
  \"referenceTwoCallObjects\": \"${caustic_grading_dir}/reference-two-call-objects.txt\",
  \"lightsAbiProbe\": \"${CMAKE_CURRENT_LIST_DIR}/lights_abi_probe.cpp\",
  \"lightsAbiReference\": \"${caustic_grading_dir}/lights-abi-reference.txt\",
  \"lightsAbiSkeleton\": \"${caustic_grading_dir}/lights-abi-skeleton.txt\",
  \"coreTargets\": \"${caustic_grading_dir}/caustic-core-targets.cmake\",
  \"coreLibrary\": \"$<TARGET_FILE:caustic_core>\",
  \"referenceObjects\": \"${caustic_grading_dir}/reference-objects.txt\",
  \"testDir\": \"${caustic_solution_tests}\",
  \"testObjects\": \"${caustic_grading_dir}/test-objects.txt\",
  \"traceReference\": \"$<TARGET_FILE:trace-reference>\",
  \"traceSkeleton\": \"$<TARGET_FILE:trace>\",
  \"compareImages\": \"$<TARGET_FILE:compare-images>\",
  \"cmake\": \"${CMAKE_COMMAND}\",
  \"generator\": \"${CMAKE_GENERATOR}\",
  \"makeProgram\": \"${CMAKE_MAKE_PROGRAM}\",
  \"cxxCompiler\": \"${CMAKE_CXX_COMPILER}\",
  \"buildType\": \"${CMAKE_BUILD_TYPE}\"
}
")
file(GENERATE OUTPUT "${CMAKE_BINARY_DIR}/bin/grade" CONTENT "#!/bin/sh
# The caustic grader (tests/grader/README.md). Generated by CMake: it knows this build.
exec python3 \"${CMAKE_CURRENT_LIST_DIR}/grade.py\" --toolchain \"${caustic_grading_dir}/toolchain.json\" \"$@\"
" FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
# grade needs these built (it links the prebuilt objects into submissions).
add_custom_target(grader ALL)
add_dependencies(grader trace-reference trace compare-images reference-objects reference-two-call-objects
                 caustic_core grader-test-objects caustic_test_main lights-abi)

# ---- Opt-in studies of the grader (tests/docs/grader.md) ----------------------------------
# Fairness: the reference graded with many seeds (about 45 CPU-seconds a seed).
set(CAUSTIC_FAIRNESS_SEEDS 200 CACHE STRING "grading seeds of the fairness study")
add_custom_target(fairness-study
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_LIST_DIR}/studies/fairness_study.py"
          --toolchain "${caustic_grading_dir}/toolchain.json" --assignment "${PROJECT_SOURCE_DIR}/assignments/monte-carlo"
          --seeds ${CAUSTIC_FAIRNESS_SEEDS} --jobs 2 --out "${CMAKE_BINARY_DIR}/fairness-study"
  USES_TERMINAL COMMENT "Fairness study: the reference graded with ${CAUSTIC_FAIRNESS_SEEDS} seeds")
add_dependencies(fairness-study grader)

# ---- The statistics' own unit tests --------------------------------------------------------
add_executable(grading-statistics-unit "${CMAKE_CURRENT_LIST_DIR}/tests/test_image_statistics.cpp")
target_link_libraries(grading-statistics-unit PRIVATE caustic_test_main caustic_grading)
set_target_properties(grading-statistics-unit PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
catch_discover_tests(grading-statistics-unit TEST_PREFIX "grading-statistics-unit: " EXTRA_ARGS ${CAUSTIC_CATCH2_NO_MATCH_FAILS}
                     PROPERTIES LABELS "unit;grader")
