// `mien`: the command-line front of the runtime.
#include <iostream>

#include "agent/cli/commands.h"
#include "config/error.h"

int main(int argc, char** argv) {
  using mien::ExitCode;
  CLI::App app("mien: a living face for conversational agents", "mien");
  mien::agent::cli::ConfigKinds kinds;
  try {
    mien::agent::cli::buildCli(app, kinds);
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // --help and --version arrive here as "successes"; every other parse error is a usage error.
    const int code = app.exit(error);
    return code == 0 ? static_cast<int>(ExitCode::kOk) : static_cast<int>(ExitCode::kBadInput);
  } catch (const mien::InputError& error) {
    std::cerr << "mien: " << error.what() << "\n";
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const std::exception& error) {
    std::cerr << "mien: " << error.what() << "\n";
    return static_cast<int>(ExitCode::kRuntimeFailure);
  }
  return static_cast<int>(ExitCode::kOk);
}
