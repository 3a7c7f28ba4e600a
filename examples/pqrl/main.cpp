// pqrl: the command line over the library. Each command group registers its
// subcommands here; commands run inside CLI11 callbacks, so every error surfaces
// from app.parse() and is mapped to an exit code in one place.
#include <fmt/format.h>

#include <cctype>
#include <iostream>
#include <new>
#include <string>

#include "examples/pqrl/cli.hpp"
#include "examples/pqrl/stop_signals.hpp"

namespace {

// One line on stderr, whatever the message holds; very long values are cut.
void print_error(const std::string& message) {
  std::cerr << "pqrl: error: " << pqrl::cli::error_line(message) << '\n';
}

// The subcommand named `name` of `app`, or nullptr.
CLI::App* subcommand_named(CLI::App* app, const std::string& name) {
  for (auto* sub : app->get_subcommands([](CLI::App*) { return true; })) {
    if (sub->check_name(name)) return sub;
  }
  return nullptr;
}

// CLI11 reports a missing required option before an unknown one, so `prime --bit 64`
// would say "--bits is required". Walk the command line first and name the first
// option the command does not have (or an unknown command).
std::string first_unknown_name(CLI::App& app, int argc, char** argv) {
  CLI::App* current = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string token = argv[i];
    if (token == "--") break;
    const bool is_option = token.size() > 1 && token[0] == '-' &&
                           !std::isdigit(static_cast<unsigned char>(token[1])) && token[1] != '.';
    if (!is_option) {
      if (CLI::App* sub = subcommand_named(current, token)) {
        current = sub;
      } else if (current == &app) {
        return fmt::format("unknown command '{}' (see pqrl --help)", token);
      }
      continue;
    }
    const std::string name = token.substr(0, token.find('='));
    const CLI::Option* option = current->get_option_no_throw(name);
    if (option == nullptr) {
      const std::string where = current == &app ? "pqrl" : "pqrl " + current->get_name();
      return fmt::format("{}: unknown option '{}' (see {} --help)", where, name, where);
    }
    // An option that takes a value consumes the next token (which may look like a number).
    if (name == token && option->get_expected_min() > 0 && i + 1 < argc) ++i;
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pqrl: parametrized quantum policies and DLP learning separations", "pqrl"};
  app.set_version_flag("--version", std::string("pqrl ") + PQRL_VERSION);
  app.require_subcommand(1);

  for (auto add_group : pqrl::cli::registered_command_groups()) add_group(app);

  try {
    // CLI11 reports a misspelt command as "a subcommand is required" and an unknown
    // option after a missing required one; name them instead.
    const std::string unknown = first_unknown_name(app, argc, argv);
    if (!unknown.empty()) {
      print_error(unknown);
      return 2;
    }
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const pqrl::cli::Interrupted& e) {
    print_error(e.what());
    return 128 + e.signal();
  } catch (const pqrl::cli::RunFailed& e) {
    print_error(e.what());
    return 3;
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
  } catch (const nlohmann::json::exception&) {
    // Every file a user names is read and checked by the commands (exit 2); JSON that
    // still fails here is data we wrote ourselves.
    print_error("internal error: unexpected JSON data");
    return 1;
  } catch (const std::bad_alloc&) {
    print_error("out of memory");
    return 1;
  } catch (const std::exception& e) {
    print_error(e.what());
    return 1;
  }
  return 0;
}
