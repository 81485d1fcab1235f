#include "multizoom/core/output_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "multizoom/core/error.hpp"

namespace multizoom {

OutputLock::OutputLock(const std::filesystem::path& dir) {
  const std::string file = (dir / kFileName).string();
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw RunError(fmt::format("{}: cannot create the lock file: {}", file, std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char buf[32] = {};
    const ssize_t got = ::pread(fd_, buf, sizeof buf - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK) {
      const std::string pid = got > 0 ? std::string(buf, static_cast<std::size_t>(got)) : "?";
      throw InputError(fmt::format(
          "{}: the output folder is in use by another multizoom process (PID {}, lock {}); wait "
          "for it to end or choose another output.dir",
          dir.string(), pid.substr(0, pid.find_first_of("\n ")), file));
    }
    throw RunError(fmt::format("{}: cannot lock: {}", file, std::strerror(err)));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 ||
      ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    const std::string cause = std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    throw RunError(fmt::format("{}: cannot write the lock file: {}", file, cause));
  }
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the descriptor drops the flock
}

}  // namespace multizoom
