#pragma once
// Whole text files: read, and written atomically (a temporary file in the
// same folder renamed over the target, so a crash never leaves a truncated
// file under the final name). Failures throw InputError naming the file.

#include <string>

namespace ptisim::slam {

// Throws InputError naming `path` when it exists but is not a regular file
// (after symlinks): a FIFO would block open() forever, a device may never
// end, a folder or socket cannot be read. A missing path passes: the
// caller's open reports it.
void RequireRegularFile(const std::string& path);
// The file's whole content (a regular file: RequireRegularFile).
std::string ReadTextFile(const std::string& path);
// Replaces `path` with `text`, atomically.
void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace ptisim::slam
