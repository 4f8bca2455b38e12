# Every C++ source follows the checked-in .clang-format: clang-format --dry-run -Werror over the
# sources of the project (not build trees). Run by the test style.SourcesFollowClangFormat.
#   cmake -DSOURCE_DIR=... -DCLANG_FORMAT=... -P format_check.cmake
set(files)
foreach(dir src calibration experiments plugins bench tests)
  file(GLOB_RECURSE found ${SOURCE_DIR}/${dir}/*.cc ${SOURCE_DIR}/${dir}/*.h)
  list(APPEND files ${found})
endforeach()
list(LENGTH files count)
execute_process(COMMAND ${CLANG_FORMAT} --dry-run -Werror ${files}
                RESULT_VARIABLE rc ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sources not formatted with .clang-format (run clang-format -i on them):\n${out}")
endif()
message(STATUS "${count} sources follow .clang-format")
