# pqrl::dlp: number theory on NTL/GMP. montgomery.hpp and int128.hpp are private kernels.
pqrl_add_module(dlp DEPENDS pqrl::core NTL::ntl GMP::gmp fmt::fmt Threads::Threads
                PRIVATE_HEADERS montgomery.hpp int128.hpp)
