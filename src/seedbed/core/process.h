// Child processes: running a program and collecting its output, and running the project's
// Python plot scripts (scripts/*.py) with Debian's interpreter, which has matplotlib, h5py and
// numpy (the python3 first on PATH may not). Shared by `seedbed fit --plot`,
// `seedbed compact --plot` and `seedbed sweep --plot`.
#pragma once

#include <string>
#include <vector>

namespace seedbed {

// Runs `argv` (argv[0] an absolute path, no PATH search) and returns its exit status, or
// 128 + the signal number if a signal ended it; its stdout and stderr are collected into
// `output`. Error if it cannot be started.
int RunProcess(const std::vector<std::string>& argv, std::string& output);

// The interpreter of the plot scripts: /usr/bin/python3 unless configured otherwise (CMake
// cache variable SEEDBED_PYTHON).
std::string PlotPython();

// Path of the script `name` (e.g. "plot_pass.py"): the installed copy
// <prefix>/share/seedbed/<name> next to the running executable if present, else the source
// tree's scripts/<name>.
std::string ScriptPath(const std::string& name);

// Runs `python script args...`. Error, with the script's own output, if the interpreter is
// missing or not executable, the script is missing, or the script exits with a non-zero status.
// `what` names the caller in messages ("--plot"). Returns the script's output.
std::string RunPythonScript(const std::string& script, const std::vector<std::string>& args,
                            const std::string& what, const std::string& python = PlotPython());

}  // namespace seedbed
