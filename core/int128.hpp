#pragma once
/// \file
/// 128-bit unsigned integer for 64×64→128 products (GCC/Clang extension; the
/// __extension__ keyword keeps -Wpedantic quiet about it).

namespace pqrl {
__extension__ typedef unsigned __int128 uint128;
}  // namespace pqrl
