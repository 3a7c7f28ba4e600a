# pqrl::quantum: the state-vector simulator. kernels.hpp (raw amplitude loops) is private.
pqrl_add_module(quantum DEPENDS pqrl::core Eigen3::Eigen fmt::fmt PRIVATE_HEADERS kernels.hpp)
