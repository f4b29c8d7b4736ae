#include "sim/campaign/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <utility>

#include "sim/io/errors.hpp"

namespace gpsatt::campaign {

FolderLock::FolderLock(const std::filesystem::path& folder) : path_(folder / kLockFileName) {
  // The holder removes the file as it releases it: a lock taken on a file no longer at the
  // path is on an orphan, so it is taken again on the path's file.
  for (int attempt = 0; attempt < 64; ++attempt) {
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      throw OutputError("cannot make the lock file " + path_.string() + ": " +
                        std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      ::close(fd);
      if (error == EINTR) continue;
      if (error == EWOULDBLOCK)
        throw InputError(folder.string() + ": error: another gpsatt holds this campaign folder (" +
                         kLockFileName + "); wait for it to end, or use another folder");
      throw OutputError("cannot lock " + path_.string() + ": " + std::strerror(error));
    }
    struct stat held {};
    struct stat named {};
    if (::fstat(fd, &held) == 0 && ::stat(path_.c_str(), &named) == 0 &&
        held.st_dev == named.st_dev && held.st_ino == named.st_ino) {
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw OutputError("cannot lock " + path_.string() + ": it is replaced again and again");
}

FolderLock::FolderLock(FolderLock&& other) noexcept
    : path_(std::move(other.path_)), fd_(other.fd_) {
  other.fd_ = -1;
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());
  ::close(fd_);
}

}  // namespace gpsatt::campaign
