# caustic_add_solution(NAME <name> DIR <dir> EXECUTABLE <program> [FALLBACK <dir>])
#
# A solution is the framework plus one set of student files (skeleton/student-files.txt).
# Files present in DIR are compiled in place, so compiler messages point at the files the
# student edits; files missing from DIR are taken from FALLBACK, skeleton/student/ unless
# given (an alternative solution of one task falls back on reference/) (copied into the
# build tree, so that their #include "..." finds DIR's headers first). Creates
#   <name>-objects : an object library (student files + the framework files that call them)
#   <program>      : the trace program, in build/bin/
# The build id recorded in every image is a hash of the solution's student files.
set(CAUSTIC_SKELETON_DIR "${CMAKE_CURRENT_LIST_DIR}/.." CACHE INTERNAL "")

function(caustic_read_student_files out_var)
  file(STRINGS "${CAUSTIC_SKELETON_DIR}/student-files.txt" lines REGEX "^[^#]")
  set(files "")
  foreach(line IN LISTS lines)
    string(REGEX MATCH "^[^ \t]+" file "${line}")
    if(file)
      list(APPEND files "${file}")
    endif()
  endforeach()
  set(${out_var} "${files}" PARENT_SCOPE)
endfunction()

function(caustic_add_solution)
  cmake_parse_arguments(ARG "" "NAME;DIR;EXECUTABLE;FALLBACK" "" ${ARGN})
  if(NOT ARG_FALLBACK)
    set(ARG_FALLBACK "${CAUSTIC_SKELETON_DIR}/student")
  endif()
  if(NOT ARG_NAME OR NOT ARG_DIR OR NOT ARG_EXECUTABLE)
    message(FATAL_ERROR "caustic_add_solution needs NAME, DIR and EXECUTABLE")
  endif()
  get_filename_component(dir "${ARG_DIR}" ABSOLUTE)
  if(NOT IS_DIRECTORY "${dir}")
    message(FATAL_ERROR "caustic_add_solution(${ARG_NAME}): ${dir} is not a directory")
  endif()
  set(fill_in "${CMAKE_BINARY_DIR}/solutions/${ARG_NAME}/fill-in")
  caustic_read_student_files(student_files)

  set(sources "")
  set(hash_input "")
  set(taken_from_skeleton "")
  foreach(file IN LISTS student_files)
    if(EXISTS "${dir}/${file}")
      set(path "${dir}/${file}")
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${path}")
    else()
      configure_file("${ARG_FALLBACK}/${file}" "${fill_in}/${file}" COPYONLY)
      set(path "${fill_in}/${file}")
      list(APPEND taken_from_skeleton "${file}")
    endif()
    if(file MATCHES "\\.cpp$")
      list(APPEND sources "${path}")
    endif()
    file(SHA256 "${path}" file_hash)
    string(APPEND hash_input "${file}:${file_hash};")
  endforeach()
  string(SHA256 build_hash "${hash_input}")
  string(SUBSTRING "${build_hash}" 0 16 build_hash)
  if(taken_from_skeleton AND NOT ARG_NAME STREQUAL "skeleton")
    message(STATUS "caustic: solution '${ARG_NAME}' takes ${taken_from_skeleton} from the skeleton")
  endif()

  set(framework "${CAUSTIC_SKELETON_DIR}/framework")
  add_library(${ARG_NAME}-objects OBJECT
    ${sources}
    "${framework}/scene.cpp"
    "${framework}/ray_tracer.cpp"
    "${framework}/integrator_factory.cpp"
    "${framework}/photon_integrator.cpp"
    "${framework}/scene_checks.cpp")
  target_include_directories(${ARG_NAME}-objects PUBLIC "${dir}" "${fill_in}" "${framework}")
  target_link_libraries(${ARG_NAME}-objects PUBLIC caustic_core caustic_warnings)

  add_executable(${ARG_EXECUTABLE} "${framework}/trace_main.cpp")
  target_link_libraries(${ARG_EXECUTABLE} PRIVATE ${ARG_NAME}-objects)
  target_compile_definitions(${ARG_EXECUTABLE} PRIVATE
    CAUSTIC_SOLUTION_NAME="${ARG_NAME}" CAUSTIC_BUILD_ID="${ARG_NAME}-${build_hash}")
  set_target_properties(${ARG_EXECUTABLE} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
endfunction()
