#include "calibration/calibrate/plot.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "seedbed/core/error.h"

extern char** environ;

namespace seedbed::calibration {

namespace fs = std::filesystem;

namespace {

// The installed script next to the executable (<prefix>/share/seedbed) if present, else the
// source tree's.
std::string Script() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed =
        exe.parent_path().parent_path() / "share/seedbed/plot_calibration.py";
    if (fs::is_regular_file(installed, ec)) return installed.string();
  }
  return SEEDBED_CALIBRATION_PLOT_SCRIPT;
}

}  // namespace

std::vector<std::string> PlotCalibration(const std::string& calibration_h5,
                                         const std::string& out_dir) {
  const std::string python = SEEDBED_PYTHON, script = Script();
  std::error_code ec;
  if (access(python.c_str(), X_OK) != 0) {
    Fail("plots: the interpreter ", python,
         " is missing (apt-get install python3-matplotlib "
         "python3-h5py)");
  }
  if (!fs::is_regular_file(script, ec)) Fail("plots: the script ", script, " is missing");
  fs::create_directories(out_dir);
  const std::string log = (fs::path(out_dir) / "plot.log").string();
  std::vector<std::string> argv{python, script, calibration_h5, out_dir};
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, python.c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) Fail("plots: cannot run ", python, ": ", std::strerror(rc));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) Fail("plots: waiting for ", python, ": ", std::strerror(errno));
  }
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    Fail("plots: ", script, " failed:\n", text.str());
  }
  std::vector<std::string> pngs;
  for (std::string line; std::getline(text, line);) {
    if (line.rfind("wrote ", 0) == 0) pngs.push_back(line.substr(6));
  }
  return pngs;
}

}  // namespace seedbed::calibration
