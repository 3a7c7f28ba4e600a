# pqrl::core: seeded randomness, atomic files, JSON helpers, the task pool. No NTL, no GMP.
pqrl_add_module(core DEPENDS Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt Threads::Threads)
