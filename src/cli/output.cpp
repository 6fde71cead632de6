// Output helpers shared by the subcommands.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <vector>

#include "commands.hpp"
#include "pathdeform/io/files.hpp"
#include "pathdeform/io/scenario.hpp"

namespace pathdeform::cli {

namespace fs = std::filesystem;

/// Writes text to `file` through a temporary file in the same directory, renamed (a reader
/// never sees a half-written file): io::writeFileAtomically.
void writeAtomically(const fs::path& file, const std::string& text) {
  io::writeFileAtomically(file.string(), text);
}

namespace {

/// The lock files' descriptors: held until the process ends, when the kernel releases the
/// locks (a crashed or killed run does not block the folder).
std::vector<int>& heldLocks() {
  static std::vector<int> fds;
  return fds;
}

}  // namespace

void checkOutputName(const std::string& out) {
  if (out.empty()) throw InputError("--out: must not be empty");
  std::size_t bad = 0;
  if (!io::isValidUtf8(out, &bad))
    throw InputError("--out: the folder name is not valid UTF-8 (byte " + std::to_string(bad) +
                     ")");
}

fs::path makeOutputDirectory(const std::string& out) {
  checkOutputName(out);
  const fs::path dir = out;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError(out + ": cannot create output directory" +
                     (ec ? " (" + ec.message() + ")" : std::string()));
  // One run per folder: two runs writing the same files would mix them.
  const fs::path lock = dir / kLockFileName;
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError("--out " + out + ": cannot create the lock file " + lock.string() + " (" +
                     std::strerror(errno) + ")");
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd);
    if (error == EWOULDBLOCK)
      throw InputError("--out " + out +
                       ": another pathdeform run is writing to this folder (it holds " +
                       lock.string() + "); wait for it to end or choose another --out");
    throw InputError("--out " + out + ": cannot lock " + lock.string() + " (" +
                     std::strerror(error) + ")");
  }
  heldLocks().push_back(fd);
  return dir;
}

}  // namespace pathdeform::cli
