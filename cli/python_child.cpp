#include "python_child.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "pgaccs/io/paths.h"

extern char** environ;

namespace pgaccs::cli {
namespace {

std::string python_executable() {
  const char* env = std::getenv("PGACCS_PYTHON");
  return env && *env ? env : "/usr/bin/python3";
}

// The environment with PYTHONPATH pointing at the package first (kept after it if set).
std::vector<std::string> child_environment() {
  std::vector<std::string> env;
  std::string python_path = "PYTHONPATH=" + python_package_dir();
  for (char** e = environ; e && *e; ++e) {
    if (std::strncmp(*e, "PYTHONPATH=", 11) == 0) {
      if ((*e)[11] != '\0') python_path += std::string(":") + (*e + 11);
    } else {
      env.emplace_back(*e);
    }
  }
  env.push_back(python_path);
  return env;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> p;
  for (std::string& s : strings) p.push_back(s.data());
  p.push_back(nullptr);
  return p;
}

}  // namespace

int run_python_module(const std::string& module, const std::vector<std::string>& args, bool quiet) {
  const std::string python = python_executable();
  std::vector<std::string> argv{python, "-m", module};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<std::string> env = child_environment();
  std::vector<char*> argv_p = pointers(argv), env_p = pointers(env);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, python.c_str(), &actions, nullptr, argv_p.data(), env_p.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    fmt::print(stderr, "error: cannot start {} ({}); figures, plot, compare and Dask sweeps need Debian's python3 "
               "with python3-numpy and python3-matplotlib (bash tools/deps.sh), or PGACCS_PYTHON set to another\n",
               python, std::strerror(rc));
    return 1;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return 1;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  fmt::print(stderr, "error: {} -m {} ended by signal {}\n", python, module, WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return 1;
}

}  // namespace pgaccs::cli
