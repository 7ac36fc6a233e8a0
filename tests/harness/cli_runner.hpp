#pragma once
// Runs the ades command line (ADES_CLI, from CMake) the way a user does and keeps its exit code
// and its stdout and stderr together.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace ades_test {

struct Result {
  int code = -1;
  std::string output;  // stdout and stderr
};

inline Result runCli(const std::string& args) {
  const std::string cmd = std::string(ADES_CLI) + " " + args + " 2>&1";
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace ades_test
