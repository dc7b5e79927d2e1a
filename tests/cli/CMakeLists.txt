# The trace programs at the edges (cli_cases.py): -o checks, atomic writes, rescue,
# interruption, numbers beyond a float, warnings and the command line. One ctest entry per
# case, each rendering tiny images; all of them take about half a minute on 2 cores.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
execute_process(COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/cli_cases.py" --list
  OUTPUT_VARIABLE cli_cases OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli_cases.py")
string(REPLACE "\n" ";" cli_cases "${cli_cases}")
foreach(entry IN LISTS cli_cases)
  string(FIND "${entry}" "|" bar)
  string(SUBSTRING "${entry}" 0 ${bar} name)
  math(EXPR start "${bar} + 1")
  string(SUBSTRING "${entry}" ${start} -1 description)
  add_test(NAME "cli: ${description}"
    COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/cli_cases.py" --case "${name}"
            --trace $<TARGET_FILE:trace-reference> --source "${PROJECT_SOURCE_DIR}"
            --work "${CMAKE_CURRENT_BINARY_DIR}/work")
  set_tests_properties("cli: ${description}" PROPERTIES LABELS "unit;cli" TIMEOUT 300)
endforeach()
