// Output helpers shared by the subcommands.
#include <fstream>

#include "commands.hpp"

namespace pathdeform::cli {

namespace fs = std::filesystem;

/// Writes text to `file` through a temporary file in the same directory, so that a reader
/// never sees a half-written file.
void writeAtomically(const fs::path& file, const std::string& text) {
  const fs::path temporary = file.parent_path() / ("." + file.filename().string() + ".tmp");
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error(temporary.string() + ": cannot write file");
  }
  std::error_code ec;
  fs::rename(temporary, file, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw std::runtime_error(file.string() + ": cannot write file");
  }
}

fs::path makeOutputDirectory(const std::string& out) {
  const fs::path dir = out;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError(out + ": cannot create output directory" +
                     (ec ? " (" + ec.message() + ")" : std::string()));
  return dir;
}

}  // namespace pathdeform::cli
