# Peer simulators built from their public sources, side by side with bench_quantum.
# Configured by run_peers.sh (a standalone project: the pqrl build never includes it).
#
# Neither peer's own top-level CMake is used: Qulacs' downloads Eigen at build time
# (ExternalProject, no network here) and PennyLane-Lightning's needs CMake 3.26. So this
# file compiles the same C++ sources their CMake compiles, with the same flags (recorded
# next to each target), against the system's Eigen and Boost. Nothing is copied: the
# sources stay where QULACS_SRC and LIGHTNING_SRC point.
cmake_minimum_required(VERSION 3.21)
project(pqrl_peers CXX)
set(CMAKE_CXX_STANDARD 20)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(benchmark REQUIRED)
find_package(OpenMP REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
set(QULACS_SRC "" CACHE PATH "Qulacs source tree (github.com/qulacs/qulacs)")
set(LIGHTNING_SRC "" CACHE PATH "PennyLane-Lightning source tree (github.com/PennyLaneAI/pennylane-lightning)")

if(QULACS_SRC)
  # csim + cppsim as qulacs/CMakeLists.txt builds them on x86-64 GCC: C++14, -march=native
  # -mfpmath=both, -D_USE_SIMD (its AVX2 kernels), OpenMP, EIGEN_NO_DEBUG.
  find_package(Boost 1.71.0 REQUIRED)
  file(GLOB qulacs_sources ${QULACS_SRC}/src/csim/*.cpp ${QULACS_SRC}/src/cppsim/*.cpp)
  add_library(qulacs_core STATIC ${qulacs_sources})
  set_target_properties(qulacs_core PROPERTIES CXX_STANDARD 14)
  target_include_directories(qulacs_core PUBLIC ${QULACS_SRC}/src ${QULACS_SRC}/include)
  target_compile_options(qulacs_core PUBLIC -march=native -mfpmath=both -pthread)
  target_compile_definitions(qulacs_core PUBLIC _USE_SIMD EIGEN_NO_DEBUG)
  target_link_libraries(qulacs_core PUBLIC Eigen3::Eigen Boost::boost OpenMP::OpenMP_CXX)
  add_executable(bench_qulacs qulacs_peer.cpp)
  target_link_libraries(bench_qulacs PRIVATE qulacs_core benchmark::benchmark)
endif()

if(LIGHTNING_SRC)
  # The lightning.qubit C++ core as pennylane_lightning/core builds it for x86-64 (gate
  # dispatcher with runtime-chosen AVX2/AVX-512 kernels, OpenMP, no BLAS, no Python).
  set(core ${LIGHTNING_SRC}/pennylane_lightning/core)
  set(lq ${core}/simulators/lightning_qubit)
  add_library(lightning_core STATIC
    ${core}/utils/RuntimeInfo.cpp ${core}/utils/UtilLinearAlg.cpp
    ${lq}/StateVectorLQubitManaged.cpp ${lq}/StateVectorLQubitRaw.cpp
    ${lq}/gates/KernelMap_X64.cpp ${lq}/gates/AssignKernelMap_AVX2.cpp
    ${lq}/gates/AssignKernelMap_AVX512.cpp ${lq}/gates/AssignKernelMap_Default.cpp
    ${lq}/gates/RegisterKernels_x64.cpp ${lq}/gates/cpu_kernels/GateImplementationsLM.cpp
    ${lq}/gates/GateIndices.cpp ${lq}/gates/RegisterKernels_AVX2.cpp
    ${lq}/gates/RegisterKernels_AVX512.cpp
    ${lq}/observables/ObservablesLQubit.cpp ${lq}/algorithms/AlgorithmsLQubit.cpp)
  set_source_files_properties(${lq}/gates/RegisterKernels_AVX2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties(${lq}/gates/RegisterKernels_AVX512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f")
  target_include_directories(lightning_core PUBLIC
    ${core} ${core}/utils ${core}/gates ${core}/algorithms ${core}/observables
    ${core}/measurements ${core}/simulators/base ${lq} ${lq}/gates ${lq}/utils
    ${lq}/algorithms ${lq}/observables ${lq}/measurements)
  target_compile_definitions(lightning_core PUBLIC _ENABLE_PLQUBIT=1 PL_USE_OMP=1)
  target_link_libraries(lightning_core PUBLIC OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS})
  add_executable(bench_lightning lightning_peer.cpp)
  target_link_libraries(bench_lightning PRIVATE lightning_core benchmark::benchmark)
endif()
