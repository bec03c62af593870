#pragma once
// Safe output folders: work goes into a hidden staging folder beside the
// target and is renamed into place by Commit(), so an interrupted run never
// leaves a half-written result under the requested name. An existing folder
// is replaced only when the user said --force, only when ptisim wrote it (it
// holds the marker file kOutputMarker), and never when it holds one of the
// command's own inputs. Staging folders left by a killed run are removed by
// the next run to the same name.

#include <string>
#include <vector>

namespace ptisim::slam {

// The file every ptisim output folder carries; --force replaces only folders
// that hold it.
inline constexpr const char* kOutputMarker = ".ptisim-output";

// What a command asks of its output: where, whether it may replace an
// earlier result there, and the files and folders it reads (no --force ever
// replaces a folder holding one of them, nor a file that is one of them).
struct OutputRequest {
  std::string path;                      // --out
  bool force = false;                    // --force
  std::vector<std::string> inputs = {};  // every input path of the command
  std::string option = "--out";          // the option that named `path`, for messages
};

// Throws InputError unless `request.path` may become an output folder: it
// does not exist, is an empty folder, or (with force) is a folder ptisim
// wrote that holds none of the inputs.
void CheckReplaceableFolder(const OutputRequest& request);
// Writes the marker into `folder` (a new output folder).
void WriteOutputMarker(const std::string& folder);
// Removes `.NAME.partial-PID` and `.NAME.old-PID` folders beside `target`
// whose process is gone (left by a killed run); an old result whose
// replacement never arrived is moved back to `target` instead. Returns how
// many folders were removed.
int RemoveStaleStaging(const std::string& target);

class StagedOutputDir {
 public:
  // Checks the request (CheckReplaceableFolder), removes stale staging
  // folders and creates a new one holding the marker. Throws InputError.
  explicit StagedOutputDir(const OutputRequest& request);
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

// Throws InputError unless `request.path` may be written as a file: it does
// not exist, or (with force) is a regular file that is none of the inputs.
void CheckWritableFile(const OutputRequest& request);

}  // namespace ptisim::slam
