#include "seedbed/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "seedbed/core/error.h"

namespace seedbed::io {

namespace fs = std::filesystem;

namespace {

// fsync of a file or directory; returns errno (0 on success).
int SyncPath(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) return errno;
  const int rc = ::fsync(fd);
  const int err = rc == 0 ? 0 : errno;
  ::close(fd);
  return err;
}

}  // namespace

AtomicFile::AtomicFile(std::string target) : target_(std::move(target)) {
  if (target_.empty()) Fail("output file: empty path");
  const fs::path parent = fs::path(target_).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    Fail(target_, ": directory '", parent.string(), "' does not exist");
  }
  temp_ = StrCat(target_, ".tmp-", ::getpid());
  fs::remove(temp_, ec);
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void AtomicFile::Commit() {
  if (committed_) Fail(target_, ": already committed");
  std::error_code ec;
  if (!fs::is_regular_file(temp_, ec)) {
    Fail(target_, ": temporary file '", temp_, "' was not written");
  }
  if (const int err = SyncPath(temp_, false); err != 0) {
    Fail(target_, ": cannot sync '", temp_, "': ", std::strerror(err));
  }
  fs::rename(temp_, target_, ec);
  if (ec) Fail(target_, ": cannot rename '", temp_, "' over it: ", ec.message());
  committed_ = true;
  fs::path parent = fs::path(target_).parent_path();
  if (parent.empty()) parent = ".";
  // The rename is already visible; a failed directory sync only weakens durability on power
  // loss, so it is not an error.
  SyncPath(parent.string(), true);
}

void WriteFileAtomically(const std::string& path,
                         const std::function<void(const std::string& temp_path)>& write) {
  AtomicFile file(path);
  write(file.TempPath());
  file.Commit();
}

}  // namespace seedbed::io
