cmake_minimum_required(VERSION 3.21)
project(pqrl VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Parametrized quantum policies and DLP learning separations")

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PQRL_BUILD_TESTS "Build the GoogleTest suites" ${PROJECT_IS_TOP_LEVEL})
option(PQRL_BUILD_EXAMPLES "Build the pqrl command line and examples" ${PROJECT_IS_TOP_LEVEL})
option(PQRL_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(PQRL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PQRL_FUZZ "Build the libFuzzer targets of tests/fuzz (clang++ only; see scripts/fuzz.sh)" OFF)
option(PQRL_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (CI turns this on)" OFF)
# The Python package's extension module (python/): ON by default when Python 3's
# development files and pybind11 (Debian's python3-dev, pybind11-dev) are found.
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
if(Python3_FOUND AND pybind11_FOUND)
  set(pqrl_python_default ON)
else()
  set(pqrl_python_default OFF)
endif()
option(PQRL_BUILD_PYTHON "Build the Python extension module pqrl._pqrl (python/)" ${pqrl_python_default})

# MPI (Debian's libopenmpi-dev): ON by default when found. With it, `mpirun -np N pqrl
# separation ...` farms the cells out over the ranks (core/task_farm.hpp); without it, or
# without mpirun, pqrl runs in one process as before.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI QUIET COMPONENTS CXX)
option(PQRL_MPI "Build with MPI: pqrl separation and sweep farm their tasks over MPI ranks" ${MPI_CXX_FOUND})
if(PQRL_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(GMP REQUIRED)
find_package(NTL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# Build flags shared by every target of ours, never leaked to consumers.
# No FP contraction, no -march=native, no -ffast-math: the classic-control
# environments must reproduce Gymnasium's float64 results bit for bit.
set(pqrl_compile_flags -Wall -Wextra -Wpedantic -Wno-unused-parameter -ffp-contract=off -fno-fast-math)
set(pqrl_link_flags)
if(PQRL_WARNINGS_AS_ERRORS)
  list(APPEND pqrl_compile_flags -Werror)
endif()
if(PQRL_SANITIZE)
  list(APPEND pqrl_compile_flags -fsanitize=address,undefined -fno-omit-frame-pointer
       -fno-sanitize-recover=undefined)
  list(APPEND pqrl_link_flags -fsanitize=address,undefined)
endif()
if(PQRL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PQRL_FUZZ needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # The libraries get the coverage instrumentation; the fuzz targets add libFuzzer's main.
  list(APPEND pqrl_compile_flags -fsanitize=fuzzer-no-link,address,undefined
       -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  list(APPEND pqrl_link_flags -fsanitize=address,undefined)
endif()
# pqrl_apply_build_flags(target): the flags above, PRIVATE to `target`.
function(pqrl_apply_build_flags target)
  target_compile_options(${target} PRIVATE ${pqrl_compile_flags})
  target_link_options(${target} PRIVATE ${pqrl_link_flags})
endfunction()

include(GNUInstallDirs)

# Every public header is included as <pqrl/MODULE/...>. In the build tree that prefix
# is a folder of links to the module folders; installed, it is include/pqrl/.
set(pqrl_build_include_dir ${PROJECT_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${pqrl_build_include_dir}/pqrl)

# pqrl_add_module(NAME DEPENDS ... PRIVATE_HEADERS ...): the library pqrl::NAME from every
# .cpp below NAME/ (subfolders included), linked PUBLIC to DEPENDS; its headers, except
# the PRIVATE_HEADERS (paths relative to NAME/), are installed under include/pqrl/NAME.
function(pqrl_add_module name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "DEPENDS;PRIVATE_HEADERS")
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${name}/*.cpp)
  add_library(pqrl_${name} STATIC ${sources})
  add_library(pqrl::${name} ALIAS pqrl_${name})
  set_target_properties(pqrl_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME pqrl_${name})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${name} ${pqrl_build_include_dir}/pqrl/${name} SYMBOLIC)
  target_include_directories(pqrl_${name} PUBLIC
    $<BUILD_INTERFACE:${pqrl_build_include_dir}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(pqrl_${name} PUBLIC cxx_std_20)
  target_link_libraries(pqrl_${name} PUBLIC ${arg_DEPENDS})
  pqrl_apply_build_flags(pqrl_${name})
  set(excludes)
  foreach(header ${arg_PRIVATE_HEADERS})
    list(APPEND excludes PATTERN ${header} EXCLUDE)
  endforeach()
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${name}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pqrl/${name}
          FILES_MATCHING PATTERN "*.hpp" ${excludes})
endfunction()

# The module graph, bottom up: core -> {dlp, quantum} -> envs -> learners.
add_subdirectory(core)
add_subdirectory(dlp)
add_subdirectory(quantum)
add_subdirectory(envs)
add_subdirectory(learners)

if(PQRL_BUILD_EXAMPLES)
  find_package(CLI11 REQUIRED)
  add_subdirectory(examples)
endif()

if(PQRL_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(PQRL_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(PQRL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

# --- install and export: find_package(pqrl) gives pqrl::core, pqrl::dlp, pqrl::quantum,
# pqrl::envs and pqrl::learners, from an install prefix or from this build tree.
include(CMakePackageConfigHelpers)
install(TARGETS pqrl_core pqrl_dlp pqrl_quantum pqrl_envs pqrl_learners
  EXPORT pqrlTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT pqrlTargets NAMESPACE pqrl:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pqrl)
configure_package_config_file(cmake/pqrlConfig.cmake.in
  ${PROJECT_BINARY_DIR}/pqrlConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pqrl)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pqrlConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pqrlConfig.cmake ${PROJECT_BINARY_DIR}/pqrlConfigVersion.cmake
  cmake/FindGMP.cmake cmake/FindNTL.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pqrl)
# find_package(pqrl) from this build tree: the targets, and the find modules beside them.
export(EXPORT pqrlTargets NAMESPACE pqrl:: FILE ${PROJECT_BINARY_DIR}/pqrlTargets.cmake)
configure_file(cmake/FindGMP.cmake ${PROJECT_BINARY_DIR}/FindGMP.cmake COPYONLY)
configure_file(cmake/FindNTL.cmake ${PROJECT_BINARY_DIR}/FindNTL.cmake COPYONLY)
