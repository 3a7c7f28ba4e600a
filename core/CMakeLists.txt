# pqrl::core: seeded randomness, atomic files, JSON helpers, the task pool. No NTL, no GMP.
# int128.hpp (the compiler's 128-bit word, for dlp's kernels and the RNG) is private.
pqrl_add_module(core DEPENDS Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt Threads::Threads
                PRIVATE_HEADERS int128.hpp)
# The task farm (task_farm.cpp) talks MPI only when built with it.
if(PQRL_MPI)
  target_link_libraries(pqrl_core PRIVATE MPI::MPI_CXX)
  target_compile_definitions(pqrl_core PRIVATE PQRL_HAVE_MPI=1)
else()
  target_compile_definitions(pqrl_core PRIVATE PQRL_HAVE_MPI=0)
endif()
