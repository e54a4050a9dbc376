// Runs the real `mien` executable (and other commands: ffprobe ...), for CLI tests.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace mien::test {

struct CommandResult {
  int code = -1;    // exit status, -1 when killed by a signal
  std::string out;  // stdout and stderr together
};

// Runs `command` through the shell: its stdout (redirect stderr in the command to keep it) and
// its exit status.
inline CommandResult runCommand(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  CommandResult result;
  if (!pipe) return result;
  std::array<char, 4096> buffer;
  while (const std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) result.out.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

// Runs `mien ARGS` through the shell from the build tree, stdout and stderr together.
inline CommandResult runMien(const std::string& args) {
  return runCommand(std::string(MIEN_BINARY_DIR) + "/mien " + args + " 2>&1");
}

}  // namespace mien::test
