# Fuzz targets (docs/fuzzing.md). Every tests/fuzz/fuzz_<name>.c except the harness is a target
# (fuzz_harness.h says what it holds), built twice:
# - test_fuzz_<name>_found, in every build, the default suite (label unit): replays the inputs
#   once found by the fuzzer, tests/fuzz/found/<name>/, expecting a clean FF_ERR_INPUT;
# - fuzz_<name>, with -DFF_FUZZ=ON and clang only: the libFuzzer binary, with ASan and UBSan, and
#   a short run (FF_FUZZ_SECONDS, default 90 s) as the ctest fuzz_<name> under the label fuzz,
#   which the default suite excludes; without the option or without clang that test is skipped
#   (77). Seeds: the files its "fuzz-seeds:" globs name, copied into <build>/tests/fuzz/<name>/seeds;
#   new inputs go to <build>/tests/fuzz/<name>/corpus, crashes to <build>/tests/fuzz/<name>/.
set(FF_FUZZ_SECONDS 90 CACHE STRING "Seconds of each fuzz target's ctest run")
file(GLOB FF_FUZZ_TARGETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.c)
list(REMOVE_ITEM FF_FUZZ_TARGETS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_harness.c ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_replay.c)
set(ff_fuzz_clang OFF)
if(CMAKE_C_COMPILER_ID MATCHES "Clang")
  set(ff_fuzz_clang ON)
endif()
if(FF_FUZZ AND NOT ff_fuzz_clang)
  message(WARNING "FF_FUZZ=ON needs clang (-DCMAKE_C_COMPILER=clang); the fuzz targets are not built")
endif()
foreach(src ${FF_FUZZ_TARGETS})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" short ${name})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/${short})

  add_executable(test_fuzz_${short}_found ${src} fuzz_replay.c fuzz_harness.c)
  target_link_libraries(test_fuzz_${short}_found PRIVATE footfe_lib)
  # The harness's LLVMFuzzerTestOneInput is unused here; fuzz_harness.c only lends its check.
  add_test(NAME test_fuzz_${short}_found COMMAND test_fuzz_${short}_found ${CMAKE_CURRENT_SOURCE_DIR}/found/${short})
  set_tests_properties(test_fuzz_${short}_found PROPERTIES LABELS unit TIMEOUT 300 SKIP_RETURN_CODE 77
                       ENVIRONMENT "FF_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

  if(FF_FUZZ AND ff_fuzz_clang)
    file(STRINGS ${src} seeds_line REGEX "fuzz-seeds:" LIMIT_COUNT 1)
    string(REGEX REPLACE ".*fuzz-seeds:[ ]*(.*)" "\\1" seeds "${seeds_line}")
    separate_arguments(seeds UNIX_COMMAND "${seeds}")
    file(MAKE_DIRECTORY ${work}/seeds ${work}/corpus)
    foreach(glob ${seeds})
      file(GLOB files ${PROJECT_SOURCE_DIR}/${glob})
      file(COPY ${files} DESTINATION ${work}/seeds)
    endforeach()
    set(dict_args "")
    file(STRINGS ${src} dict_line REGEX "fuzz-dict:" LIMIT_COUNT 1)
    if(dict_line)
      string(REGEX REPLACE ".*fuzz-dict:[ ]*([^ ]+).*" "\\1" dict "${dict_line}")
      set(dict_args -dict=${CMAKE_CURRENT_SOURCE_DIR}/${dict})
    endif()
    add_executable(${name} ${src} fuzz_harness.c)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${name} PRIVATE footfe_lib)
    add_test(NAME ${name} COMMAND ${name} -max_total_time=${FF_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
             -max_len=65536 -print_final_stats=1 ${dict_args} -artifact_prefix=${work}/ ${work}/corpus ${work}/seeds)
    set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 3600 ENVIRONMENT "FF_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  else()
    if(FF_FUZZ)
      set(why "the compiler is ${CMAKE_C_COMPILER_ID}, not clang")
    else()
      set(why "built without -DFF_FUZZ=ON")
    endif()
    add_test(NAME ${name} COMMAND sh -c "echo '${name}: skipped: ${why} (tools/test.sh -L fuzz builds build-fuzz with clang)'; exit 77")
    set_tests_properties(${name} PROPERTIES LABELS fuzz SKIP_RETURN_CODE 77)
  endif()
endforeach()
