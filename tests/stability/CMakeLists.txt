# The stability suite (ctest label `stability`): scenes built to break one method each
# (tests/scenes/stability/), rendered by every method over several seeds; what must hold
# is asserted in test_stability.cpp, and stability-report writes the instructor notes'
# table (tests/docs/stability.md; make_figures.py draws it).
caustic_add_test_program(reference-stability SOLUTION reference LABELS stability SOURCES
  test_stability.cpp
  test_spawn_ray.cpp
  stability_render.cpp)
target_include_directories(reference-stability PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(stability-report stability_report.cpp stability_render.cpp)
target_link_libraries(stability-report PRIVATE reference-objects)
target_compile_definitions(stability-report PRIVATE CAUSTIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(stability-report PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
