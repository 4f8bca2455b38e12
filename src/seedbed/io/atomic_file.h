// Atomic replacement of an output file: write everything to "<path>.tmp-<pid>", then sync it and
// rename it over <path> in one step. A reader (or a restart after a crash) sees either the old
// complete file or the new complete file, never a partial one; a failed write leaves the old file
// untouched and removes the temporary.
#pragma once

#include <functional>
#include <string>

namespace seedbed::io {

class AtomicFile {
 public:
  // Picks the temporary path; removes a stale temporary of the same name (same pid) if present.
  // Error if the target's directory does not exist.
  explicit AtomicFile(std::string target);
  ~AtomicFile();  // removes the temporary unless Commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& TargetPath() const { return target_; }
  const std::string& TempPath() const { return temp_; }
  // fsyncs the temporary, renames it over the target and fsyncs the directory. The temporary
  // must have been written and closed. Error (naming both paths) if it is missing or the rename
  // fails; the target is then unchanged.
  void Commit();

 private:
  std::string target_;
  std::string temp_;
  bool committed_ = false;
};

// Calls `write(temp_path)`, which must create and close the file, then commits it over `path`.
// If `write` throws, the temporary is removed and the exception propagates.
void WriteFileAtomically(const std::string& path,
                         const std::function<void(const std::string& temp_path)>& write);

}  // namespace seedbed::io
