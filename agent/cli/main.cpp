// `mien`: the command-line front of the runtime.
#include <iostream>
#include <new>
#include <string>
#include <string_view>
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

// "mien fap info": the command the words of argv name, as far as they name subcommands.
std::string commandOf(CLI::App& app, int argc, char** argv) {
  std::string command = "mien";
  CLI::App* current = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    CLI::App* next = nullptr;
    for (CLI::App* subcommand : current->get_subcommands({}))
      if (!word.starts_with('-') && subcommand->check_name(word)) next = subcommand;
    if (!next) break;
    command += " " + next->get_name();
    current = next;
  }
  return command;
}

// The text after `prefix` in `text` when `text` starts with it; empty otherwise.
std::string_view after(std::string_view text, std::string_view prefix) {
  return text.starts_with(prefix) ? text.substr(prefix.size()) : std::string_view{};
}

// A CLI11 usage error in mien's one wording, naming the option or argument and the command:
//   agent::cli(): option --fps of `mien say`, expected one of 25, 30, 60 but got "7"
std::string usageText(const CLI::ParseError& error, const std::string& command) {
  const std::string text = error.what();
  const std::string of = " of `" + command + "`";
  const auto worded = [&](std::string what, std::string_view expected, std::string_view got) {
    return mien::errorText("agent::cli", what + of, expected, got);
  };
  const std::string_view view = text;
  if (const auto extra = after(view, "The following argument was not expected: "); !extra.empty())
    return worded("argument " + mien::quote(extra), "the arguments and options of `" + command + " --help`",
                  "an unexpected argument");
  if (const auto extra = after(view, "The following arguments were not expected: "); !extra.empty())
    return worded("arguments " + mien::quote(extra), "the arguments and options of `" + command + " --help`",
                  "unexpected arguments");
  if (text == "A subcommand is required") {
    return worded("command", "a subcommand (`" + command + " --help` lists them)", "none");
  }
  if (text.ends_with(" is required")) {
    return worded(text.substr(0, text.size() - 12), "a value (it is required)", "nothing");
  }
  if (const auto conversion = after(view, "Could not convert: "); !conversion.empty()) {
    const std::size_t equals = conversion.find(" = ");
    const std::string name(conversion.substr(0, equals));
    const std::string_view value = equals == std::string_view::npos ? "" : conversion.substr(equals + 3);
    return worded("option " + name, "a number of the option's type (`" + command + " --help`)",
                  mien::quote(value));
  }
  // "NAME: MESSAGE": validators (mien's say "expected ... but got ..."; CLI11's Range and IsMember
  // say "Value V not in range A to B" and "V not in {A,B}") and argument counts.
  const std::size_t colon = text.find(": ");
  if (colon != std::string::npos) {
    const std::string name = text.substr(0, colon);
    const std::string_view message = view.substr(colon + 2);
    if (const auto expected = after(message, "expected "); !expected.empty()) {
      const std::size_t but = expected.rfind(" but got ");
      if (but != std::string_view::npos)
        return worded("option " + name, expected.substr(0, but), expected.substr(but + 9));
    }
    if (const auto range = after(message, "Value "); !range.empty()) {
      const std::size_t at = range.find(" not in range ");
      const std::size_t to = range.find(" to ", at == std::string_view::npos ? 0 : at + 14);
      if (at != std::string_view::npos && to != std::string_view::npos) {
        return worded("option " + name,
                      "a number in [" + std::string(range.substr(at + 14, to - at - 14)) + ", " +
                          std::string(range.substr(to + 4)) + "]",
                      mien::quote(range.substr(0, at)));
      }
    }
    const std::size_t member = message.find(" not in {");
    if (member != std::string_view::npos && message.ends_with("}")) {
      std::string choices(message.substr(member + 9, message.size() - member - 10));
      for (std::size_t comma = choices.find(','); comma != std::string::npos;
           comma = choices.find(',', comma + 2))
        choices.replace(comma, 1, ", ");
      return worded("option " + name, "one of " + choices, mien::quote(message.substr(0, member)));
    }
    if (message.find(" required ") != std::string_view::npos && message.ends_with(" missing"))
      return worded("option " + name, "a value", "nothing");
  }
  return worded("command line", "the arguments and options of `" + command + " --help`", mien::quote(text));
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
    if (error.get_exit_code() == 0) return app.exit(error);
    std::cerr << "mien: " << usageText(error, commandOf(app, argc, argv)) << "\n";
    return static_cast<int>(ExitCode::kBadInput);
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
