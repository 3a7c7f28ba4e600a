# pqrl::core: seeded randomness, atomic files, JSON helpers, the task pool. No NTL, no GMP.
# int128.hpp (the compiler's 128-bit word, for dlp's kernels and the RNG) is private.
pqrl_add_module(core DEPENDS Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt Threads::Threads
                PRIVATE_HEADERS int128.hpp)
