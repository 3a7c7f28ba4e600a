# pqrl::envs: Gymnasium's contract and every environment. checks.hpp is private.
pqrl_add_module(envs DEPENDS pqrl::dlp pqrl::quantum Eigen3::Eigen fmt::fmt PRIVATE_HEADERS checks.hpp)
