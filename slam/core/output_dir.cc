#include "slam/core/output_dir.h"

#include <signal.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <filesystem>
#include <system_error>

#include "slam/core/error.h"
#include "slam/core/text_file.h"

namespace fs = std::filesystem;

namespace ptisim::slam {
namespace {

[[noreturn]] void Refuse(const OutputRequest& r, const std::string& what) {
  throw InputError(InputLocation{r.path, 0, 0, r.option}, what);
}

fs::path Normal(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
  return ec ? fs::absolute(path).lexically_normal() : p;
}

// Whether `inner` is `outer` or lies inside it (both canonical).
bool IsWithin(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

// The first input that `path` (a folder) holds, or "".
std::string HeldInput(const fs::path& folder, const std::vector<std::string>& inputs) {
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (input.empty() || !fs::exists(input, ec)) continue;  // e.g. a built-in name
    if (IsWithin(Normal(input), folder)) return input;
  }
  return "";
}

bool ProcessIsGone(pid_t pid) { return ::kill(pid, 0) != 0 && errno == ESRCH; }

// The PID at the end of `name` after `prefix`, or 0.
pid_t PidAfter(const std::string& name, const std::string& prefix) {
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0)
    return 0;
  const std::string digits = name.substr(prefix.size());
  if (digits.size() > 9) return 0;
  for (char c : digits) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return 0;
  }
  return static_cast<pid_t>(std::stol(digits));
}

}  // namespace

void CheckReplaceableFolder(const OutputRequest& r) {
  if (r.path.empty()) Refuse(r, "no output folder given");
  const fs::path target = Normal(r.path);
  std::error_code ec;
  const fs::file_status status = fs::status(target, ec);
  if (!fs::exists(status)) return;
  if (!fs::is_directory(status)) {
    Refuse(r, "exists and is not a folder; choose another " + r.option);
  }
  if (fs::directory_iterator(target, ec) == fs::directory_iterator()) return;  // empty
  if (!r.force) {
    Refuse(r, "output folder exists and is not empty; choose another or pass --force");
  }
  if (!fs::exists(target / kOutputMarker, ec)) {
    Refuse(r, std::string("ptisim did not write this folder (it has no ") +
                  kOutputMarker + "), so --force will not replace it; choose another " +
                  r.option + " or remove it yourself");
  }
  const std::string held = HeldInput(target, r.inputs);
  if (!held.empty()) {
    Refuse(r, "holds " + held +
                  ", an input of this command, so --force will not replace it; choose "
                  "another " +
                  r.option);
  }
}

void WriteOutputMarker(const std::string& folder) {
  WriteTextFile((fs::path(folder) / kOutputMarker).string(),
                "Written by ptisim. `--force` may replace this folder.\n");
}

int RemoveStaleStaging(const std::string& target) {
  const fs::path t = fs::absolute(target).lexically_normal();
  const std::string name = t.filename().string();
  int removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(t.parent_path(), ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string entry = it->path().filename().string();
    const pid_t staging_pid = PidAfter(entry, "." + name + ".partial-");
    const pid_t old_pid = PidAfter(entry, "." + name + ".old-");
    const pid_t pid = staging_pid > 0 ? staging_pid : old_pid;
    if (pid <= 0 || pid == ::getpid() || !ProcessIsGone(pid)) continue;
    std::error_code op_ec;
    if (old_pid > 0 && !fs::exists(t, op_ec)) {
      // Killed between moving the old result aside and the new one in:
      // the old result is still the user's, so it goes back.
      fs::rename(it->path(), t, op_ec);
    } else if (fs::remove_all(it->path(), op_ec) > 0) {
      ++removed;
    }
  }
  return removed;
}

StagedOutputDir::StagedOutputDir(const OutputRequest& request) : target_(request.path) {
  CheckReplaceableFolder(request);
  const fs::path t = fs::absolute(target_).lexically_normal();
  std::error_code ec;
  fs::create_directories(t.parent_path(), ec);
  RemoveStaleStaging(target_);
  const std::string name = t.filename().string();
  staging_ = (t.parent_path() / ("." + name + ".partial-" + std::to_string(::getpid())))
                 .string();
  fs::remove_all(staging_, ec);
  if (!fs::create_directories(staging_, ec)) {
    Refuse(request, "cannot create folder " + staging_ + ": " + ec.message());
  }
  WriteOutputMarker(staging_);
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

void CheckWritableFile(const OutputRequest& r) {
  std::error_code ec;
  const fs::file_status status = fs::status(r.path, ec);
  if (!fs::exists(status)) return;
  if (!fs::is_regular_file(status)) {
    Refuse(r, "exists and is not a regular file; choose another " + r.option);
  }
  if (!r.force) Refuse(r, "file exists; choose another or pass --force");
  const fs::path target = Normal(r.path);
  for (const std::string& input : r.inputs) {
    if (!input.empty() && Normal(input) == target) {
      Refuse(r, "is an input of this command, so --force will not replace it");
    }
  }
}

}  // namespace ptisim::slam
