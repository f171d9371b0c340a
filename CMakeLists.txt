# footfe — nonlinear finite-element solver of the human foot.
cmake_minimum_required(VERSION 3.18)
project(footfe VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# -O3: the element kernels (small fixed-size loops) vectorise; measured, a hex8 tangent and
# residual 10.7 -> 5.5 us (linear) and 16.7 -> 9.6 us (neo-Hookean NLGEOM) per element.
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O3 -g -DNDEBUG")

option(FF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# POSIX and BSD extras of glibc (M_PI, strdup, mkstemp, ...) while staying in C11.
add_compile_definitions(_DEFAULT_SOURCE)
option(FF_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; ASan and UBSan everywhere, docs/fuzzing.md)" OFF)
if(FF_SANITIZE OR FF_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FF_FUZZ AND CMAKE_C_COMPILER_ID MATCHES "Clang")
  # Coverage feedback for libFuzzer in the library too; the targets link -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(OpenMP REQUIRED COMPONENTS C)
find_package(PkgConfig REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
# cairo draws the pictures (src/post: footprint, charts, surface views); it appears only there.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# assimp is loaded at run time, on the first surface import (src/mesh/import.c): footfe needs its
# headers and the soname of the library found here, not a link.
find_library(ASSIMP_LIBRARY_FILE NAMES assimp HINTS ${ASSIMP_LIBRARY_DIRS} REQUIRED)
execute_process(COMMAND ${CMAKE_OBJDUMP} -p ${ASSIMP_LIBRARY_FILE} OUTPUT_VARIABLE ff_assimp_dynamic
                RESULT_VARIABLE ff_objdump_rc)
string(REGEX MATCH "SONAME[ \t]+([^ \t\r\n]+)" ff_assimp_soname_line "${ff_assimp_dynamic}")
if(NOT ff_objdump_rc EQUAL 0 OR NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "cannot read the soname of ${ASSIMP_LIBRARY_FILE} with '${CMAKE_OBJDUMP} -p'")
endif()
set(FF_ASSIMP_SONAME ${CMAKE_MATCH_1})
message(STATUS "assimp: ${ASSIMP_LIBRARY_FILE}, loaded at run time as ${FF_ASSIMP_SONAME}")
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
# UMFPACK (sparse LU, the second linear-solver backend) and AMD, which it calls; from the same
# SuiteSparse as CHOLMOD (Debian's libsuitesparse-dev).
find_path(UMFPACK_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(UMFPACK_LIBRARY umfpack REQUIRED)
find_library(AMD_LIBRARY amd REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)

# The library: every .c under src/ except the command-line front end.
file(GLOB_RECURSE FF_LIB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.c)
list(FILTER FF_LIB_SOURCES EXCLUDE REGEX "/src/cli/")
add_library(footfe_lib STATIC ${FF_LIB_SOURCES})
set_target_properties(footfe_lib PROPERTIES OUTPUT_NAME footfe)
target_include_directories(footfe_lib PUBLIC ${PROJECT_SOURCE_DIR}/include
                                      PRIVATE ${PROJECT_SOURCE_DIR}/src ${CHOLMOD_INCLUDE_DIR} ${UMFPACK_INCLUDE_DIR}
                                              ${ASSIMP_INCLUDE_DIRS})
target_compile_definitions(footfe_lib PUBLIC FF_VERSION="${PROJECT_VERSION}"
                                       PRIVATE FF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               FF_ASSIMP_SONAME="${FF_ASSIMP_SONAME}")
target_link_libraries(footfe_lib PUBLIC OpenMP::OpenMP_C PkgConfig::YAML
                      PkgConfig::CJSON ZLIB::ZLIB PNG::PNG ${UMFPACK_LIBRARY} ${CHOLMOD_LIBRARY} ${AMD_LIBRARY}
                      ${SUITESPARSECONFIG_LIBRARY}
                      ${CMAKE_DL_LIBS} m
                      PRIVATE PkgConfig::CAIRO)

file(GLOB FF_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.c)
add_executable(footfe ${FF_CLI_SOURCES})
target_include_directories(footfe PRIVATE ${PROJECT_SOURCE_DIR}/src)
# footfe stance finds the shipped case files in the source tree unless told otherwise (--cases).
target_compile_definitions(footfe PRIVATE FF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(footfe PRIVATE footfe_lib)

# Tools (generators, benchmarks): each tools/*.c and bench/*.c is one program. They see the public
# headers only (include/footfe, plus CHOLMOD's for ffbench's bare-CHOLMOD baseline), not src/.
file(GLOB FF_TOOL_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tools/*.c ${PROJECT_SOURCE_DIR}/bench/*.c)
foreach(src ${FF_TOOL_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(${name} PRIVATE footfe_lib)
endforeach()

enable_testing()
add_subdirectory(tests)
