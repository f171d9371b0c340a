# Every tests/test_*.c is one test program. Its label (unit, verification, regression, slow)
# is read from a line "ctest-label: LABEL" in the file; tests labelled slow are excluded from
# the default run (ctest -LE slow) and run with ctest -L slow.
# A test that cannot run here (missing optional data) prints why and returns 77 (skipped).
# Optional "ctest-args: ..." gives command-line arguments; "ctest-timeout: N" a timeout in s.
file(GLOB FF_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${FF_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  file(STRINGS ${src} label_line REGEX "ctest-label:" LIMIT_COUNT 1)
  string(REGEX REPLACE ".*ctest-label:[ ]*([a-z]+).*" "\\1" label "${label_line}")
  if(NOT label)
    message(FATAL_ERROR "${src}: no 'ctest-label:' line")
  endif()
  file(STRINGS ${src} args_line REGEX "ctest-args:" LIMIT_COUNT 1)
  set(args "")
  if(args_line)
    string(REGEX REPLACE ".*ctest-args:[ ]*(.*)\\*/.*" "\\1" args "${args_line}")
    string(STRIP "${args}" args)
    separate_arguments(args UNIX_COMMAND "${args}")
  endif()
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}
                             ${CHOLMOD_INCLUDE_DIR})
  target_compile_definitions(${name} PRIVATE FF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             FF_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_link_libraries(${name} PRIVATE footfe_lib)
  add_test(NAME ${name} COMMAND ${name} ${args} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  file(STRINGS ${src} timeout_line REGEX "ctest-timeout:" LIMIT_COUNT 1)
  set(timeout 300)
  if(timeout_line)
    string(REGEX REPLACE ".*ctest-timeout:[ ]*([0-9]+).*" "\\1" timeout "${timeout_line}")
  endif()
  set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT ${timeout} SKIP_RETURN_CODE 77
                       ENVIRONMENT "FF_SOURCE_DIR=${PROJECT_SOURCE_DIR};FF_FOOTFE=$<TARGET_FILE:footfe>;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
endforeach()
add_subdirectory(fuzz)
