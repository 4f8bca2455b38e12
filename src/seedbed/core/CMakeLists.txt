# Sources of seedbed::core.
target_sources(seedbed PRIVATE config.cc log.cc progress.cc process.cc)

# The plot scripts (scripts/*.py) run with Debian's interpreter, which has matplotlib, h5py and
# numpy (the python3 first on PATH may not); core/process.h.
set(SEEDBED_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter with matplotlib for plots")
set_source_files_properties(process.cc TARGET_DIRECTORY seedbed PROPERTIES COMPILE_DEFINITIONS
  "SEEDBED_PYTHON=\"${SEEDBED_PYTHON}\";SEEDBED_SCRIPTS_DIR=\"${CMAKE_SOURCE_DIR}/scripts\"")
