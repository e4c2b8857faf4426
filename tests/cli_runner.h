// Runs the galio binary for command-line tests: exit status and everything it printed.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace galio {
namespace test_cli {

struct Result {
  int status;
  std::string output;  // stdout and stderr
};

inline Result Galio(const std::string& args) {
  const std::string cmd = std::string(GALIO_BINARY) + " " + args + " 2>&1";
  Result r{-1, ""};
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof(buffer), pipe)) r.output.append(buffer, n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

}  // namespace test_cli
}  // namespace galio
