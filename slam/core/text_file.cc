#include "slam/core/text_file.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "slam/core/error.h"

namespace ptisim::slam {

std::string ReadTextFile(const std::string& path) {
  // Opening a FIFO blocks until a writer comes; a folder or a device is no
  // text file either.
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    throw InputError(
        InputLocation{path, 0, 0, ""},
        std::filesystem::is_directory(status)
            ? "is a folder, not a file"
            : "is not a regular file (a FIFO, socket or device); give a file");
  }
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
