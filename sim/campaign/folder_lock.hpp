// One gpsatt at a time in a campaign folder: an exclusive lock (flock) on FOLDER/campaign.lock,
// held while the object lives, by a new campaign, a resume, a replay, a merge's output and a
// sweep (under MPI, by rank 0 alone). A second one fails at once instead of waiting, or of
// doing the same runs again beside the first.
#pragma once

#include <filesystem>

namespace gpsatt::campaign {

inline constexpr const char* kLockFileName = "campaign.lock";

class FolderLock {
 public:
  // InputError naming the folder if another process holds it; OutputError if the lock file
  // cannot be made. The folder must exist.
  explicit FolderLock(const std::filesystem::path& folder);
  // Removes the lock file (it holds nothing), then releases the lock.
  ~FolderLock();
  FolderLock(FolderLock&& other) noexcept;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  FolderLock& operator=(FolderLock&&) = delete;

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

}  // namespace gpsatt::campaign
