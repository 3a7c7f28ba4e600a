# pqrl::dlp: number theory on NTL/GMP. montgomery.hpp is a private kernel.
pqrl_add_module(dlp DEPENDS pqrl::core NTL::ntl GMP::gmp fmt::fmt Threads::Threads
                PRIVATE_HEADERS montgomery.hpp)
