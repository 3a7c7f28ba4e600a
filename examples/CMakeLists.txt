# The pqrl command line: every .cpp in examples/pqrl/ is part of it. Each command
# group lives in its own <group>_commands.cpp and registers itself from main.cpp.
file(GLOB pqrl_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pqrl/*.cpp)
add_executable(pqrl ${pqrl_cli_sources})
target_link_libraries(pqrl PRIVATE pqrl::learners CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
pqrl_apply_build_flags(pqrl)
target_include_directories(pqrl PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(pqrl PRIVATE PQRL_VERSION="${PROJECT_VERSION}")
install(TARGETS pqrl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The library alone trains the paper's CartPole agent (see the file's comment).
add_executable(train_cartpole train_cartpole.cpp)
target_link_libraries(train_cartpole PRIVATE pqrl::learners fmt::fmt)
pqrl_apply_build_flags(train_cartpole)

# Lemma 5 across its parameter grid (envs/dlp/README.md shows its table).
add_executable(lemma5_table lemma5_table.cpp)
target_link_libraries(lemma5_table PRIVATE pqrl::envs fmt::fmt)
pqrl_apply_build_flags(lemma5_table)

# Benchmarks: one executable per examples/benchmarks/<name>_benchmark.cpp, named bench_<name>.
if(PQRL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB pqrl_benchmark_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/*_benchmark.cpp)
  foreach(source ${pqrl_benchmark_sources})
    get_filename_component(name ${source} NAME_WE)
    string(REGEX REPLACE "_benchmark$" "" name ${name})
    add_executable(bench_${name} ${source})
    target_link_libraries(bench_${name} PRIVATE pqrl::learners benchmark::benchmark)
    pqrl_apply_build_flags(bench_${name})
  endforeach()
endif()
