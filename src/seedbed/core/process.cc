#include "seedbed/core/process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "seedbed/core/error.h"

extern char** environ;

namespace seedbed {

int RunProcess(const std::vector<std::string>& argv, std::string& output) {
  SEEDBED_ASSERT(!argv.empty());
  int fds[2];
  if (pipe(fds) != 0) Fail("cannot create a pipe to run ", argv[0], ": ", std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0].c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    Fail("cannot run ", argv[0], ": ", std::strerror(rc));
  }
  output.clear();
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n > 0) {
      output.append(buf, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) Fail("waiting for ", argv[0], ": ", std::strerror(errno));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

std::string PlotPython() { return SEEDBED_PYTHON; }

std::string ScriptPath(const std::string& name) {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "seedbed" / name;
    if (std::filesystem::exists(installed)) return installed.string();
  }
  return (std::filesystem::path(SEEDBED_SCRIPTS_DIR) / name).string();
}

std::string RunPythonScript(const std::string& script, const std::vector<std::string>& args,
                            const std::string& what, const std::string& python) {
  if (access(python.c_str(), X_OK) != 0) {
    Fail(what, ": the Python interpreter ", python,
         " is missing or not executable (plots need Debian's python3 with matplotlib and h5py: "
         "apt-get install python3-matplotlib python3-h5py)");
  }
  if (!std::filesystem::exists(script)) Fail(what, ": the plot script ", script, " is missing");
  std::vector<std::string> argv = {python, script};
  argv.insert(argv.end(), args.begin(), args.end());
  std::string output;
  const int status = RunProcess(argv, output);
  if (status != 0) {
    std::string command = python + " " + script;
    for (const auto& a : args) command += " " + a;
    Fail(what, ": ", command, " failed (exit status ", status, ")",
         output.empty() ? std::string() : ":\n" + output);
  }
  return output;
}

}  // namespace seedbed
