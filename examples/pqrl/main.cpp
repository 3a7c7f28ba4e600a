// pqrl: the command line over the library. Each command group registers its
// subcommands here; commands run inside CLI11 callbacks, so every error surfaces
// from app.parse() and is mapped to an exit code in one place.
#include <fmt/format.h>

#include <iostream>
#include <new>
#include <string>

#include "examples/pqrl/cli.hpp"

namespace {

// One line on stderr, whatever the message holds.
void print_error(const std::string& message) {
  std::string line = message;
  for (char& c : line) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  std::cerr << "pqrl: error: " << line << '\n';
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pqrl: parametrized quantum policies and DLP learning separations", "pqrl"};
  app.set_version_flag("--version", std::string("pqrl ") + PQRL_VERSION);
  app.require_subcommand(1);

  for (auto add_group : pqrl::cli::registered_command_groups()) add_group(app);

  try {
    // CLI11 reports a misspelt command as "a subcommand is required"; name it instead.
    if (argc > 1 && argv[1][0] != '-') {
      const std::string name = argv[1];
      bool known = false;
      for (const auto* sub : app.get_subcommands([](CLI::App*) { return true; }))
        known |= sub->check_name(name);
      if (!known) {
        print_error(fmt::format("unknown command '{}' (see pqrl --help)", name));
        return 2;
      }
    }
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    print_error(e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    print_error(e.what());
    return 2;
  } catch (const std::domain_error& e) {
    print_error(e.what());
    return 2;
  } catch (const std::out_of_range& e) {
    print_error(e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    print_error("out of memory");
    return 1;
  } catch (const std::exception& e) {
    print_error(e.what());
    return 1;
  }
  return 0;
}
