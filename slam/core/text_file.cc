#include "slam/core/text_file.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "slam/core/error.h"

namespace ptisim::slam {

void RequireRegularFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status) || fs::is_regular_file(status)) return;
  const char* kind = fs::is_directory(status) ? "a folder"
                     : fs::is_fifo(status)    ? "a FIFO"
                     : fs::is_socket(status)  ? "a socket"
                                              : "a device or special file";
  throw InputError(InputLocation{path, 0, 0, ""},
                   std::string("is ") + kind + ", not a regular file");
}

std::string ReadTextFile(const std::string& path) {
  RequireRegularFile(path);
  std::ifstream in(path);
  if (!in) throw InputError(InputLocation{path, 0, 0, ""}, "cannot open file");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteTextFile(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) throw InputError(InputLocation{path, 0, 0, ""}, "cannot write file");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError(InputLocation{path, 0, 0, ""}, "cannot write file");
  }
}

}  // namespace ptisim::slam
