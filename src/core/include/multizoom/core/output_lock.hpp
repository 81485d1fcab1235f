#pragma once
/// An exclusive lock on an output folder, held for a run's lifetime, so that two runs never write
/// into one folder (docs/io.md).
#include <filesystem>

namespace multizoom {

/// flock(2) on `DIR/.multizoom.lock`, which holds the PID of the holder. The lock is released when
/// the object is destroyed or the process ends (also on kill -9: the kernel drops it).
class OutputLock {
 public:
  /// Name of the lock file inside the locked folder.
  static constexpr const char* kFileName = ".multizoom.lock";
  /// Takes the lock on `dir` (which must exist) without waiting. Throws InputError naming the
  /// folder and the holder's PID when another process holds it, RunError when it cannot be made.
  explicit OutputLock(const std::filesystem::path& dir);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace multizoom
