// Fuzzes the sequence reader (slam::OpenSequence: the folders `ptisim slam`
// runs on) in both layouts, TUM (rgb.txt, camera.yaml) and EuRoC
// (mav0/cam0/data.csv, sensor.yaml), with PTI-Sim's segmentation.txt. One
// input is the folder's files:
// kSequenceFiles, separated by kFileSeparator (tests/fuzz/fuzz_util.h).
// The images the indices name are not read: that is SLAM's input, not the
// sequence's.

#include <filesystem>
#include <string>
#include <string_view>

#include "slam/core/sequence.h"
#include "tests/fuzz/fuzz_util.h"

namespace ptisim::fuzz {

void FuzzOneInput(std::string_view input) {
  const std::string dir = ScratchDir() + "/sequence";
  WriteFileSet(dir, kSequenceFiles, input);
  const std::string fallback = dir + "/" + kSequenceFallbackCamera;
  const slam::Sequence sequence =
      slam::OpenSequence(dir, std::filesystem::exists(fallback) ? fallback : "");
  // What OpenSequence promises of a sequence it opened (slam/core/sequence.h).
  CheckPromise(!sequence.frames.empty(), "OpenSequence returned no frames");
  CheckPromise(sequence.camera.Check(), "OpenSequence returned invalid intrinsics");
}

}  // namespace ptisim::fuzz
