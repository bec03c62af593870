#include "slam/core/output_dir.h"

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "slam/core/error.h"

namespace fs = std::filesystem;

namespace ptisim::slam {
namespace {

bool NonEmptyDirOrFile(const fs::path& p) {
  std::error_code ec;
  if (!fs::exists(p, ec)) return false;
  if (!fs::is_directory(p, ec)) return true;
  return fs::directory_iterator(p, ec) != fs::directory_iterator();
}

}  // namespace

StagedOutputDir::StagedOutputDir(const std::string& target, bool force)
    : target_(target) {
  if (target.empty())
    throw InputError(InputLocation{"--out", 0, 0, ""}, "no output folder given");
  const fs::path t = fs::absolute(target).lexically_normal();
  if (NonEmptyDirOrFile(t) && !force) {
    throw InputError(
        InputLocation{target, 0, 0, "--out"},
        "output folder exists and is not empty; choose another or pass --force");
  }
  std::error_code ec;
  fs::create_directories(t.parent_path(), ec);
  const std::string name = t.filename().string();
  staging_ = (t.parent_path() / ("." + name + ".partial-" + std::to_string(::getpid())))
                 .string();
  fs::remove_all(staging_, ec);
  if (!fs::create_directories(staging_, ec)) {
    throw InputError(InputLocation{target, 0, 0, "--out"},
                     "cannot create folder " + staging_ + ": " + ec.message());
  }
}

StagedOutputDir::~StagedOutputDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

std::string StagedOutputDir::Path(const std::string& relative) const {
  return (fs::path(staging_) / relative).string();
}

void StagedOutputDir::Commit() {
  std::error_code ec;
  const fs::path t = fs::absolute(target_).lexically_normal();
  fs::path old;
  if (fs::exists(t, ec)) {
    old = t.parent_path() /
          ("." + t.filename().string() + ".old-" + std::to_string(::getpid()));
    fs::rename(t, old, ec);
    if (ec)
      throw InputError(InputLocation{target_, 0, 0, "--out"},
                       "cannot replace: " + ec.message());
  }
  fs::rename(staging_, t, ec);
  if (ec)
    throw InputError(InputLocation{target_, 0, 0, "--out"},
                     "cannot move results in place: " + ec.message());
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

void CheckWritableFile(const std::string& path, bool force) {
  std::error_code ec;
  if (fs::exists(path, ec) && !force) {
    throw InputError(InputLocation{path, 0, 0, "--out"},
                     "file exists; choose another or pass --force");
  }
}

}  // namespace ptisim::slam
