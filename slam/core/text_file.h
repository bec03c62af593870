#pragma once
// Whole text files: read, and written atomically (a temporary file in the
// same folder renamed over the target, so a crash never leaves a truncated
// file under the final name). Failures throw InputError naming the file.

#include <string>

namespace ptisim::slam {

// The file's whole content; a folder, FIFO or device is refused.
std::string ReadTextFile(const std::string& path);
// Replaces `path` with `text`, atomically.
void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace ptisim::slam
