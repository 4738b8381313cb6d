#include "apps/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace flapbody::app {

namespace {

enum class TargetKind { Missing, RegularFile, WriteThrough, Directory, DanglingLink };

TargetKind classify(const std::string& path) {
  struct stat link_info {};
  if (::lstat(path.c_str(), &link_info) != 0) return TargetKind::Missing;
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) return TargetKind::DanglingLink;
  if (S_ISDIR(info.st_mode)) return TargetKind::Directory;
  if (S_ISREG(link_info.st_mode)) return TargetKind::RegularFile;
  return TargetKind::WriteThrough;  // a link (to anything but a folder) or a special file
}

std::string folderOf(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

std::string systemReason() { return std::strerror(errno); }

/// The bytes of `write`'s output, so that a write-through target sees all or an I/O error.
std::string formatInMemory(const std::function<void(std::ostream&)>& write) {
  std::ostringstream out;
  out.precision(17);
  write(out);
  return out.str();
}

/// True if `path` is the file this process's stdout writes to (/dev/stdout, /proc/self/fd/1):
/// a second open of it would have its own offset, and what the process prints after the
/// file would overwrite it when stdout is a regular file.
bool isOwnStdout(const std::string& path) {
  struct stat target {
  }, out{};
  return ::stat(path.c_str(), &target) == 0 && ::fstat(STDOUT_FILENO, &out) == 0 &&
         target.st_dev == out.st_dev && target.st_ino == out.st_ino;
}

void writeThrough(const std::string& path, const std::string& bytes) {
  if (isOwnStdout(path)) {
    std::cout << bytes << std::flush;
    if (!std::cout) throw std::runtime_error(path + ": write to stdout failed");
    return;
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0)
    throw std::runtime_error(path + ": cannot be opened for writing (" + systemReason() + ")");
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = systemReason();
      ::close(fd);
      throw std::runtime_error(path + ": write failed after " + std::to_string(done) + " of " +
                               std::to_string(bytes.size()) + " bytes (" + why + ")");
    }
    done += static_cast<size_t>(n);
  }
  if (::close(fd) != 0) throw std::runtime_error(path + ": write failed (" + systemReason() + ")");
}

void writeReplacing(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  try {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot be written (cannot create " + tmp + ")");
    out.precision(17);
    write(out);
    out.flush();
    if (!out) throw std::runtime_error(path + ": write failed");
    out.close();
    if (!out) throw std::runtime_error(path + ": write failed");
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw std::runtime_error(path + ": cannot be written (rename from " + tmp +
                               " failed: " + systemReason() + ")");
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
}

}  // namespace

void checkOutputPath(const std::string& flag, const std::string& path) {
  const std::string named = flag + " '" + path + "'";
  if (path.empty()) throw std::invalid_argument(flag + ": the output path is empty");
  switch (classify(path)) {
    case TargetKind::Directory:
      throw std::invalid_argument(named + ": is a folder, not a file");
    case TargetKind::DanglingLink:
      throw std::invalid_argument(named + ": is a symbolic link to nothing (it is not replaced)");
    case TargetKind::WriteThrough:
      if (::access(path.c_str(), W_OK) != 0)
        throw std::invalid_argument(named + ": is not writable (" + systemReason() + ")");
      return;
    case TargetKind::Missing:
    case TargetKind::RegularFile: {
      const std::string folder = folderOf(path);
      struct stat info {};
      if (::stat(folder.c_str(), &info) != 0 || !S_ISDIR(info.st_mode))
        throw std::invalid_argument(named + ": the folder '" + folder + "' does not exist");
      if (::access(folder.c_str(), W_OK | X_OK) != 0)
        throw std::invalid_argument(named + ": the folder '" + folder + "' is not writable (" +
                                    systemReason() + ")");
      return;
    }
  }
}

void writeOutputFile(const std::string& path, const std::function<void(std::ostream&)>& write) {
  switch (classify(path)) {
    case TargetKind::WriteThrough:
      writeThrough(path, formatInMemory(write));
      return;
    case TargetKind::Directory:
      throw std::runtime_error(path + ": is a folder, not a file");
    case TargetKind::DanglingLink:
      throw std::runtime_error(path + ": is a symbolic link to nothing (it is not replaced)");
    case TargetKind::Missing:
    case TargetKind::RegularFile:
      writeReplacing(path, write);
      return;
  }
}

}  // namespace flapbody::app
