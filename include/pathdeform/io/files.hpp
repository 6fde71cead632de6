#pragma once
/// Output files written so that nobody sees half of one.

#include <string>

namespace pathdeform::io {

/// Writes `bytes` to `file` through a temporary file in the same folder (a hidden name unique
/// to the process and the call), flushed to disk, then renamed over `file`: a reader, a second
/// run writing the same folder, or a crash sees the old file or the new one, never a part.
/// Throws std::runtime_error "cannot write 'FILE': REASON" and removes the temporary file.
/// Every file the library and the command line write goes through it.
void writeFileAtomically(const std::string& file, const std::string& bytes);

}  // namespace pathdeform::io
