// dlp command group: isprime (the rest of the group arrives with dlp/).
#include <NTL/ZZ.h>

#include <iostream>

#include "dlp/bigint.hpp"
#include "examples/pqrl/cli.hpp"

namespace pqrl::cli {

namespace {

void add_dlp_commands(CLI::App& app) {
  auto* isprime = app.add_subcommand("isprime", "Print 'prime' or 'composite' for a decimal integer N");
  auto n_text = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  isprime->add_option("N", *n_text, "decimal integer")->required();
  isprime->add_flag("--json", *json, "print one JSON object");
  isprime->callback([n_text, json] {
    const dlp::BigInt n = dlp::parse_bigint(*n_text, "N");
    const bool prime = n > 1 && NTL::ProbPrime(n, 40);
    if (*json) {
      print_json({{"n", *n_text}, {"prime", prime}});
    } else {
      std::cout << (prime ? "prime" : "composite") << '\n';
    }
  });
}

const CommandRegistration registration{10, add_dlp_commands};

}  // namespace

}  // namespace pqrl::cli
