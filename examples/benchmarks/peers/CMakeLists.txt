# Peer simulators built from their public sources, side by side with bench_quantum.
# Configured by run_peers.sh (a standalone project: the pqrl build never includes it).
cmake_minimum_required(VERSION 3.21)
project(pqrl_peers CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(benchmark REQUIRED)
set(QULACS_SRC "" CACHE PATH "Qulacs source tree (github.com/qulacs/qulacs)")
set(LIGHTNING_SRC "" CACHE PATH "PennyLane-Lightning source tree (github.com/PennyLaneAI/pennylane-lightning)")

if(QULACS_SRC)
  # Qulacs' own CMake builds csim/cppsim; no Python, no tests, no GPU.
  set(USE_PYTHON No CACHE BOOL "" FORCE)
  set(USE_TEST No CACHE BOOL "" FORCE)
  set(USE_GPU No CACHE BOOL "" FORCE)
  add_subdirectory(${QULACS_SRC} qulacs EXCLUDE_FROM_ALL)
  add_executable(bench_qulacs qulacs_peer.cpp)
  target_include_directories(bench_qulacs PRIVATE ${QULACS_SRC}/src ${QULACS_SRC}/include)
  target_link_libraries(bench_qulacs PRIVATE cppsim_static csim_static benchmark::benchmark)
endif()

if(LIGHTNING_SRC)
  # The C++ core only (lightning.qubit backend), as its own CMake offers it.
  set(ENABLE_PYTHON OFF CACHE BOOL "" FORCE)
  set(PL_BACKEND "lightning_qubit" CACHE STRING "" FORCE)
  add_subdirectory(${LIGHTNING_SRC} lightning EXCLUDE_FROM_ALL)
  add_executable(bench_lightning lightning_peer.cpp)
  target_link_libraries(bench_lightning PRIVATE lightning_qubit benchmark::benchmark)
endif()
