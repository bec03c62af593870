#pragma once
// Safe output folders: work goes into a hidden staging folder beside the
// target and is renamed into place by Commit(), so an interrupted run never
// leaves a half-written result under the requested name, and an existing
// non-empty folder is replaced only when the user said --force.

#include <string>

namespace ptisim::slam {

class StagedOutputDir {
 public:
  // Throws InputError when `target` exists and is non-empty and `force` is
  // false, or when the staging folder cannot be created.
  StagedOutputDir(const std::string& target, bool force);
  // Removes the staging folder if Commit() was not reached.
  ~StagedOutputDir();
  StagedOutputDir(const StagedOutputDir&) = delete;
  StagedOutputDir& operator=(const StagedOutputDir&) = delete;

  // Where to write now: a path inside the staging folder.
  std::string Path(const std::string& relative) const;
  const std::string& staging() const { return staging_; }
  // Moves the staging folder to the target (replacing the old one if forced).
  void Commit();

 private:
  std::string target_;
  std::string staging_;
  bool committed_ = false;
};

// Refuses to replace an existing file unless `force`; throws InputError.
void CheckWritableFile(const std::string& path, bool force);

}  // namespace ptisim::slam
