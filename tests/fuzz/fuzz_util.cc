#include "tests/fuzz/fuzz_util.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace ptisim::fuzz {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Die(const std::string& what, const std::error_code& ec) {
  std::fprintf(stderr, "fuzz harness: %s: %s\n", what.c_str(), ec.message().c_str());
  std::abort();
}

// The first usable of $TMPDIR, /dev/shm (memory: rewriting a file per input
// costs no disk) and /tmp.
fs::path TempRoot() {
  std::error_code ec;
  if (const char* tmp = std::getenv("TMPDIR"); tmp && *tmp && fs::is_directory(tmp, ec))
    return tmp;
  if (fs::is_directory("/dev/shm", ec) && access("/dev/shm", W_OK) == 0)
    return "/dev/shm";
  return "/tmp";
}

void RemoveScratchDir() {
  std::error_code ec;
  fs::remove_all(ScratchDir(), ec);  // at exit: nothing left to report to
}

}  // namespace

void CheckPromise(bool promise, const char* what) {
  if (promise) return;
  std::fprintf(stderr, "==fuzz== FINDING: broken promise: %s\n", what);
  std::abort();
}

const std::string& ScratchDir() {
  static const std::string dir = [] {
    const fs::path path = TempRoot() / ("ptisim_fuzz_" + std::to_string(getpid()));
    std::error_code ec;
    fs::remove_all(path, ec);  // a dead process of the same id left it
    if (!fs::create_directories(path, ec)) Die("cannot create " + path.string(), ec);
    return path.string();
  }();
  static const bool registered = std::atexit(RemoveScratchDir) == 0;
  (void)registered;
  return dir;
}

std::string ScratchFile(const std::string& name, std::string_view bytes) {
  const std::string path = ScratchDir() + "/" + name;
  WriteFileOrDie(path, bytes);
  return path;
}

void WriteFileOrDie(const std::string& path, std::string_view bytes) {
  std::error_code ec;
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (ec) Die("cannot create the folder of " + path, ec);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) Die("cannot write " + path, std::make_error_code(std::errc::io_error));
}

std::vector<std::string_view> SplitFiles(std::string_view input, size_t max_parts) {
  std::vector<std::string_view> parts;
  while (parts.size() + 1 < max_parts) {
    const size_t at = input.find(kFileSeparator);
    if (at == std::string_view::npos) break;
    parts.push_back(input.substr(0, at));
    input.remove_prefix(at + 1);
  }
  if (max_parts > 0) parts.push_back(input);
  return parts;
}

std::string JoinFiles(const std::vector<std::string>& parts) {
  std::string joined;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) joined += kFileSeparator;
    joined += parts[i];
  }
  return joined;
}

uint64_t Fnv1a64(std::string_view bytes) {
  uint64_t h = 14695981039346656037ULL;
  for (const char c : bytes) {
    h ^= static_cast<uint8_t>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

void WriteFileSet(const std::string& dir, const std::vector<std::string>& names,
                  std::string_view input) {
  std::error_code ec;
  fs::remove_all(dir, ec);
  if (ec) Die("cannot empty " + dir, ec);
  if (!fs::create_directories(dir, ec)) Die("cannot create " + dir, ec);
  const std::vector<std::string_view> parts = SplitFiles(input, names.size());
  for (size_t i = 0; i < parts.size(); ++i) {
    if (!parts[i].empty()) WriteFileOrDie(dir + "/" + names[i], parts[i]);
  }
}

}  // namespace ptisim::fuzz
