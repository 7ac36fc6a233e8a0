#include "ades/sim/network_builder.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace ades::sim {
namespace {

constexpr const char* kDefaultSumoHome = "/usr/share/sumo";
constexpr const char* kOutputName = "network.net.xml";

bool isRegularFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool isDirectory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The tool's "Error: ..." lines with their indented continuation lines; the last lines of the
/// log when it printed none.
std::string errorLines(const std::string& log) {
  std::istringstream in(log);
  std::string line, errors;
  std::vector<std::string> all;
  bool in_error = false;
  while (std::getline(in, line)) {
    all.push_back(line);
    if (line.rfind("Error:", 0) == 0) {
      in_error = true;
    } else if (!(in_error && !line.empty() && (line[0] == ' ' || line[0] == '\t'))) {
      in_error = false;
    }
    if (in_error) errors += line + "\n";
  }
  if (errors.empty()) {
    const size_t first = all.size() > 20 ? all.size() - 20 : 0;
    for (size_t i = first; i < all.size(); ++i) errors += all[i] + "\n";
  }
  while (!errors.empty() && errors.back() == '\n') errors.pop_back();
  return errors;
}

/// The environment for the child: ours, plus SUMO_HOME when it is not set.
std::vector<std::string> childEnvironment() {
  std::vector<std::string> env;
  bool has_sumo_home = false;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    env.emplace_back(*e);
    if (env.back().rfind("SUMO_HOME=", 0) == 0) has_sumo_home = true;
  }
  if (!has_sumo_home) env.push_back(std::string("SUMO_HOME=") + kDefaultSumoHome);
  return env;
}

/// Runs argv[0] (looked up on PATH, no shell) with stdout and stderr written to log_path, and
/// throws NetworkBuildError unless it exits 0 and output_path then exists.
void runTool(const std::vector<std::string>& args, const std::string& log_path,
             const std::string& output_path) {
  const std::string& tool = args.front();
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::vector<std::string> env_strings = childEnvironment();
  std::vector<char*> envp;
  for (auto& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, tool.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    throw NetworkBuildError(tool + ": could not be started: " + std::strerror(rc));
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      throw NetworkBuildError(tool + ": waitpid failed: " + std::strerror(errno));
    }
  }

  std::string command;
  for (const auto& a : args) command += (command.empty() ? "" : " ") + a;
  const std::string log = readFile(log_path);
  if (WIFSIGNALED(status)) {
    throw NetworkBuildError(tool + " was killed by signal " + std::to_string(WTERMSIG(status)) +
                            " (command: " + command + ", log: " + log_path + ")\n" +
                            errorLines(log));
  }
  const int exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (exit_code != 0) {
    throw NetworkBuildError(tool + " failed with exit code " + std::to_string(exit_code) +
                            " (command: " + command + ", log: " + log_path + ")\n" +
                            errorLines(log));
  }
  if (!isRegularFile(output_path)) {
    throw NetworkBuildError(tool + " exited 0 but did not write " + output_path + " (command: " +
                            command + ", log: " + log_path + ")\n" + errorLines(log));
  }
}

void requireFile(const std::string& path, const char* what) {
  if (path.empty()) throw NetworkBuildError(std::string("no ") + what + " given");
  if (!isRegularFile(path)) {
    throw NetworkBuildError(std::string(what) + " '" + path + "' does not exist or is not a file");
  }
}

std::string prepareOutput(const std::string& work_dir) {
  if (!isDirectory(work_dir)) {
    throw NetworkBuildError("work directory '" + work_dir + "' does not exist");
  }
  const std::string out = work_dir + "/" + kOutputName;
  // A stale file from an earlier build must not pass for this build's output.
  if (::unlink(out.c_str()) != 0 && errno != ENOENT) {
    throw NetworkBuildError("cannot remove stale " + out + ": " + std::strerror(errno));
  }
  return out;
}

}  // namespace

std::string buildNetwork(const NetworkSpec& spec, const std::string& work_dir, std::uint32_t seed) {
  switch (spec.kind) {
    case NetworkSpec::Kind::kNetFile:
      requireFile(spec.net_file, "net file");
      return spec.net_file;

    case NetworkSpec::Kind::kPlainXml: {
      requireFile(spec.node_file, "node file");
      requireFile(spec.edge_file, "edge file");
      const std::string out = prepareOutput(work_dir);
      // Node coordinates stay as written (no shift of the bounding box to the origin), so
      // scenario positions and test expectations use the plain XML's coordinates.
      runTool({"netconvert", "--node-files", spec.node_file, "--edge-files", spec.edge_file, "-o",
               out, "--seed", std::to_string(toolSeed(seed)), "--no-turnarounds", "true",
               "--offset.disable-normalization", "true"},
              work_dir + "/netconvert.log", out);
      return out;
    }

    case NetworkSpec::Kind::kNetgenerate: {
      const std::string& type = spec.netgenerate_type;
      if (type != "grid" && type != "spider" && type != "rand") {
        throw NetworkBuildError("netgenerate type '" + type + "' is not one of grid, spider, rand");
      }
      const std::string out = prepareOutput(work_dir);
      std::vector<std::string> args = {"netgenerate", "--" + type};
      for (const auto& [key, value] : spec.netgenerate_options) {
        args.push_back(key.rfind("--", 0) == 0 ? key : "--" + key);
        args.push_back(value);
      }
      args.insert(args.end(), {"-o", out, "--seed", std::to_string(toolSeed(seed))});
      runTool(args, work_dir + "/netgenerate.log", out);
      return out;
    }

    case NetworkSpec::Kind::kOsm: {
      requireFile(spec.osm_file, "OpenStreetMap file");
      const std::string out = prepareOutput(work_dir);
      // The typemap-free defaults import highway ways; joined junctions and guessed signals
      // give an urban layout. netconvert needs SUMO_HOME for its data (runTool sets it).
      runTool(
          {"netconvert", "--osm-files", spec.osm_file, "-o", out, "--seed",
           std::to_string(toolSeed(seed)), "--geometry.remove", "true", "--ramps.guess", "true",
           "--junctions.join", "true", "--tls.guess-signals", "true", "--no-turnarounds", "true"},
          work_dir + "/netconvert.log", out);
      return out;
    }

    case NetworkSpec::Kind::kOpenDrive: {
      requireFile(spec.opendrive_file, "OpenDRIVE file");
      const std::string out = prepareOutput(work_dir);
      // netconvert imports the driving lanes of every road with their widths and geometry; road
      // ids become edge ids (lanes right of the reference line drive along it, "-ID" the
      // others). Coordinates stay as written, like the plain XML form's.
      runTool({"netconvert", "--opendrive-files", spec.opendrive_file, "-o", out, "--seed",
               std::to_string(toolSeed(seed)), "--no-turnarounds", "true",
               "--offset.disable-normalization", "true"},
              work_dir + "/netconvert.log", out);
      return out;
    }
  }
  throw NetworkBuildError("unknown NetworkSpec kind");
}

}  // namespace ades::sim
