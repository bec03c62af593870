#pragma once
// What the libFuzzer targets of tests/fuzz share (tools/fuzz builds and runs
// them; `tools/fuzz --help`).
//
// Every target defines FuzzOneInput(); fuzz_entry.cc calls it for each input
// and treats slam::InputError as the correct answer to bad input. Any other
// exception, a crash, a sanitizer report, a leak, a timeout or too much memory
// is a finding.
//
// Parsers that take a path get the input as a file in this process's scratch
// folder, rewritten per input. Parsers that read a folder (a sequence, a sweep)
// get one input split into several files: the parts between kFileSeparator
// bytes, in a fixed order of names per target; an empty or missing part is a
// file that does not exist.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace ptisim::fuzz {

// Defined by each fuzz target: parses one input. Throwing slam::InputError is
// a correct outcome.
void FuzzOneInput(std::string_view input);

// Aborts, a finding, unless `promise` holds: something a parser guarantees of
// what it accepted (e.g. options it returns pass their own Check()).
void CheckPromise(bool promise, const char* what);

// ASCII record separator: no meaning in YAML, JSON, CSV or TUM text, so the
// files of a folder-shaped input can hold anything else.
constexpr char kFileSeparator = '\x1e';

// A folder of this process's own under $TMPDIR (else /dev/shm, else /tmp),
// created on the first call and removed at exit.
const std::string& ScratchDir();

// ScratchDir()/name holding `bytes` (replaced per input); returns its path.
std::string ScratchFile(const std::string& name, std::string_view bytes);

// `bytes` as the whole content of `path`, creating its folders. Aborts when
// it cannot (the harness failed, not the parser).
void WriteFileOrDie(const std::string& path, std::string_view bytes);

// The parts of `input` between separators; at most `max_parts`, the last
// keeping any further separators.
std::vector<std::string_view> SplitFiles(std::string_view input, size_t max_parts);
// The inverse, for seeds: the parts joined by separators.
std::string JoinFiles(const std::vector<std::string>& parts);

// The files of the folder-shaped inputs, in the order of their parts (the
// seeds of tools/fuzz are packed in the same order).
// sequence: a TUM index, a EuRoC index, the camera settings of either layout,
// and a settings file outside both that is passed as the fallback camera.
inline const std::vector<std::string> kSequenceFiles = {"rgb.txt",
                                                        "mav0/cam0/data.csv",
                                                        "camera.yaml",
                                                        "mav0/cam0/sensor.yaml",
                                                        "fallback/camera.yaml",
                                                        "segmentation.txt"};
// The fallback camera settings among them (OpenSequence's second argument).
inline const std::string kSequenceFallbackCamera = "fallback/camera.yaml";
// sweep_results: a sweep folder's manifest and two of its jobs' reports, and
// report.json, read when there is no manifest (a single `ptisim run` folder).
inline const std::vector<std::string> kSweepFiles = {
    "sweep.json", "runs/job_0001/report.json", "runs/job_0002/report.json",
    "report.json"};

// A vocabulary file's checksum (slam/bow/vocabulary.cc): FNV-1a, 64 bits.
uint64_t Fnv1a64(std::string_view bytes);

// Empties `dir`, then writes part i of `input` (SplitFiles) to dir/names[i]
// when it is not empty; names may hold subfolders ("mav0/cam0/data.csv").
void WriteFileSet(const std::string& dir, const std::vector<std::string>& names,
                  std::string_view input);

}  // namespace ptisim::fuzz
