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
if(PQRL_SANITIZE)
  list(APPEND pqrl_compile_flags -fsanitize=address,undefined -fno-omit-frame-pointer
       -fno-sanitize-recover=undefined)
  list(APPEND pqrl_link_flags -fsanitize=address,undefined)
endif()
# pqrl_apply_build_flags(target): the flags above, PRIVATE to `target`.
function(pqrl_apply_build_flags target)
  target_compile_options(${target} PRIVATE ${pqrl_compile_flags})
  target_link_options(${target} PRIVATE ${pqrl_link_flags})
endfunction()

include(GNUInstallDirs)

add_subdirectory(dlp)
add_subdirectory(envs)
add_subdirectory(learners)

if(PQRL_BUILD_EXAMPLES)
  find_package(CLI11 REQUIRED)
  add_subdirectory(examples)
endif()

if(PQRL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

# --- install and export: find_package(pqrl) gives pqrl::dlp, pqrl::envs, pqrl::learners
include(CMakePackageConfigHelpers)
install(TARGETS pqrl_dlp pqrl_envs pqrl_learners
  EXPORT pqrlTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(module dlp envs learners)
  install(DIRECTORY ${module}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${module}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(EXPORT pqrlTargets NAMESPACE pqrl:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pqrl)
configure_package_config_file(cmake/pqrlConfig.cmake.in
  ${PROJECT_BINARY_DIR}/pqrlConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pqrl)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pqrlConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pqrlConfig.cmake ${PROJECT_BINARY_DIR}/pqrlConfigVersion.cmake
  cmake/FindGMP.cmake cmake/FindNTL.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pqrl)
export(EXPORT pqrlTargets NAMESPACE pqrl:: FILE ${PROJECT_BINARY_DIR}/pqrlTargets.cmake)
