// Atomic output files (include/pathdeform/io/files.hpp).

#include "pathdeform/io/files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace pathdeform::io {

void writeFileAtomically(const std::string& file, const std::string& bytes) {
  namespace fs = std::filesystem;
  const fs::path target(file);
  // Unique per process and call: two runs (or two threads) never share a temporary file.
  static std::atomic<unsigned long> counter{0};
  std::string name = target.filename().string();
  name.insert(name.begin(), '.');
  name.append(".tmp.");
  name.append(std::to_string(static_cast<long>(::getpid())));
  name.push_back('.');
  name.append(std::to_string(counter.fetch_add(1)));
  const fs::path temporary = target.parent_path() / name;
  auto fail = [&](const std::string& reason, bool remove) {
    if (remove) ::unlink(temporary.c_str());
    throw std::runtime_error("cannot write '" + file + "': " + reason);
  };
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) fail(std::strerror(errno), false);
  const char* data = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string reason = std::strerror(n < 0 ? errno : EIO);
      ::close(fd);
      fail(reason, true);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  // On disk before it gets its name: after a crash the name holds the old file or the new.
  if (::fsync(fd) != 0) {
    const std::string reason = std::strerror(errno);
    ::close(fd);
    fail(reason, true);
  }
  if (::close(fd) != 0) fail(std::strerror(errno), true);
  if (::rename(temporary.c_str(), target.c_str()) != 0) fail(std::strerror(errno), true);
}

}  // namespace pathdeform::io
