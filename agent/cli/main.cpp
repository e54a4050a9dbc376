// `mien`: the command-line front of the runtime.
#include <iostream>
#include <new>
#include <string>
#include <system_error>

#include "agent/cli/commands.h"
#include "config/error.h"

namespace {

// Throws InputError for a word where `app` or one of its subcommands expects a subcommand name and
// none matches, so that `mien frobnicate` says so rather than CLI11's "A subcommand is required".
// Stops at the first option: what follows may be an option's value.
void rejectUnknownCommand(CLI::App& app, int argc, char** argv) {
  CLI::App* current = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.starts_with('-')) return;
    const auto subcommands = current->get_subcommands({});
    if (subcommands.empty()) return;
    CLI::App* next = nullptr;
    std::string names;
    for (CLI::App* subcommand : subcommands) {
      if (subcommand->check_name(word)) next = subcommand;
      names += (names.empty() ? "" : ", ") + subcommand->get_name();
    }
    if (!next) {
      if (current->get_require_subcommand_min() == 0) return;
      const std::string where = current == &app ? "mien" : "mien " + current->get_name();
      throw mien::InputError(mien::errorText("agent::cli",
                                             "command " + mien::quote(word) + " of `" + where + "`",
                                             "one of: " + names, "an unknown command"));
    }
    current = next;
  }
}

}  // namespace

int main(int argc, char** argv) {
  using mien::ExitCode;
  CLI::App app("mien: a living face for conversational agents", "mien");
  mien::agent::cli::ConfigKinds kinds;
  try {
    mien::agent::cli::buildCli(app, kinds);
    rejectUnknownCommand(app, argc, argv);
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // --help and --version arrive here as "successes"; every other parse error is a usage error.
    const int code = app.exit(error);
    return code == 0 ? static_cast<int>(ExitCode::kOk) : static_cast<int>(ExitCode::kBadInput);
  } catch (const mien::InputError& error) {
    std::cerr << "mien: " << error.what() << "\n";
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const mien::RuntimeError& error) {
    std::cerr << "mien: " << error.what() << "\n";
    return static_cast<int>(ExitCode::kRuntimeFailure);
  } catch (const std::bad_alloc&) {
    std::cerr << "mien: " << mien::errorText("agent::cli", "out of memory") << "\n";
    return static_cast<int>(ExitCode::kRuntimeFailure);
  } catch (const std::system_error& error) {
    // The environment (a file system, a socket) failed: its text names what.
    std::cerr << "mien: " << mien::errorText("agent::cli", error.what()) << "\n";
    return static_cast<int>(ExitCode::kRuntimeFailure);
  } catch (const std::exception&) {
    // Any other library exception (vector::_M_range_check, a JSON library's number overflow ...)
    // is a mien bug: its text speaks of the library, not of the user's input, so it is not shown.
    std::cerr << "mien: "
              << mien::errorText("agent::cli", "internal error",
                                 "input errors named by file and field (please report the command line)",
                                 "an unexpected library exception")
              << "\n";
    return static_cast<int>(ExitCode::kRuntimeFailure);
  }
  return static_cast<int>(ExitCode::kOk);
}
