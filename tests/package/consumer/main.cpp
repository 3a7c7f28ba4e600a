// A downstream program linking only pqrl::dlp from the installed package.
#include <iostream>

#include "dlp/bigint.hpp"

int main() {
  pqrl::Rng rng(7);
  const pqrl::dlp::BigInt bound = pqrl::dlp::parse_bigint("1000000000000000000000");
  const pqrl::dlp::BigInt value = pqrl::dlp::random_below(rng, bound);
  if (value < 0 || value >= bound) return 1;
  std::cout << "consumer ok " << pqrl::dlp::to_string(bound) << '\n';
  return 0;
}
