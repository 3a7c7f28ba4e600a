// A downstream program linking only pqrl::dlp from the installed package.
#include <iostream>

#include "dlp/bigint.hpp"
#include "dlp/dlog.hpp"
#include "dlp/group.hpp"
#include "dlp/primality.hpp"

int main() {
  pqrl::Rng rng(7);
  const pqrl::dlp::BigInt bound = pqrl::dlp::parse_bigint("1000000000000000000000");
  const pqrl::dlp::BigInt value = pqrl::dlp::random_below(rng, bound);
  if (value < 0 || value >= bound) return 1;
  // 2^61 − 1 is prime; ψ13 = 3317044064679887385961981 is a strong pseudoprime to bases 2..41.
  if (!pqrl::dlp::is_prime(pqrl::dlp::parse_bigint("2305843009213693951"))) return 2;
  if (pqrl::dlp::is_prime(pqrl::dlp::parse_bigint("3317044064679887385961981"))) return 3;
  const pqrl::dlp::Group group(pqrl::dlp::parse_bigint("1000000007"));
  const pqrl::dlp::BigInt g = group.smallest_generator();  // 5
  const pqrl::dlp::BigInt x = group.pow(g, pqrl::dlp::BigInt(123456789));
  if (g != 5 || pqrl::dlp::dlog(group, g, x) != 123456789) return 4;
  std::cout << "consumer ok " << pqrl::dlp::to_string(bound) << " g=" << g << '\n';
  return 0;
}
