#include "slam/core/sequence.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <sstream>

#include "slam/core/error.h"
#include "slam/core/text_file.h"

namespace fs = std::filesystem;

namespace ptisim::slam {
namespace {

[[noreturn]] void Fail(const std::string& file, int line, const std::string& field,
                       const std::string& what) {
  throw InputError(InputLocation{file, line, 0, field}, what);
}

// Splits on commas and whitespace.
std::vector<std::string> Fields(const std::string& line) {
  std::string s = line;
  for (char& c : s) {
    if (c == ',') c = ' ';
  }
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string f; in >> f;) out.push_back(f);
  return out;
}

// Calls `f(fields, line_no)` for each line of the text file at `path` that
// is neither blank nor a '#' comment; fields split at commas and blanks.
void ForEachDataLine(const std::string& path,
                     const std::function<void(const std::vector<std::string>&, int)>& f) {
  std::istringstream in(ReadTextFile(path));
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const std::vector<std::string> fields = Fields(line);
    if (!fields.empty() && fields[0][0] != '#') f(fields, line_no);
  }
}

bool ParseDouble(const std::string& s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' && std::isfinite(*v);
}

bool AllDigits(const std::string& s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Decimal seconds "[-]W[.F]" to nanoseconds digit by digit: binary floating
// point would lose the last nanoseconds of a 19-digit stamp. nullopt when
// the text is not of that form or the value leaves int64 nanoseconds.
std::optional<TimestampNs> DecimalSecondsToNs(const std::string& s) {
  const bool negative = s[0] == '-';
  const std::string digits = s.substr(negative || s[0] == '+' ? 1 : 0);
  const size_t dot = digits.find('.');
  const std::string whole = digits.substr(0, dot);
  std::string frac = dot == std::string::npos ? "" : digits.substr(dot + 1);
  if (!AllDigits(whole) || !AllDigits(frac)) return std::nullopt;
  frac.resize(9, '0');  // truncates below the nanosecond
  int64_t w = 0;        // ".5" has no whole part
  const auto [end, ec] = std::from_chars(whole.data(), whole.data() + whole.size(), w);
  int64_t ns = 0;
  if ((!whole.empty() && (ec != std::errc() || end != whole.data() + whole.size())) ||
      __builtin_mul_overflow(w, kNsPerSecond, &ns) ||
      __builtin_add_overflow(ns, std::stoll(frac), &ns)) {
    return std::nullopt;
  }
  return negative ? -ns : ns;
}

// A timestamp in seconds (TUM's files) as integer nanoseconds; InputError at
// `file`:`line` when it is not a number or leaves the int64 range (+-292 years).
TimestampNs ParseSecondsToNs(const std::string& s, const std::string& file, int line) {
  double v = 0;
  if (!ParseDouble(s, &v)) Fail(file, line, "timestamp", "'" + s + "' is not a number");
  const bool decimal = s.find_first_of("eExXnN") == std::string::npos;
  const std::optional<TimestampNs> t_ns = decimal ? DecimalSecondsToNs(s)
                                          : std::abs(v * 1e9) < 0x1p63
                                              ? std::optional(SecondsToNs(v))
                                              : std::nullopt;
  if (!t_ns) {
    Fail(file, line, "timestamp",
         "'" + s + "' s is outside the int64 nanosecond range (+-9.2e9 s)");
  }
  return *t_ns;
}

// A timestamp in integer nanoseconds (EuRoC's files); InputError at
// `file`:`line` unless it is an integer that fits int64.
TimestampNs ParseNs(const std::string& s, const std::string& file, int line) {
  TimestampNs t_ns = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), t_ns);
  if (ec == std::errc::result_out_of_range) {
    Fail(file, line, "timestamp",
         "'" + s + "' ns does not fit int64 nanoseconds (at most 19 digits)");
  }
  if (ec != std::errc() || end != s.data() + s.size()) {
    Fail(file, line, "timestamp", "'" + s + "' is not an integer number of nanoseconds");
  }
  return t_ns;
}

// A pose from text fields: translation t[0..2], quaternion x y z w at q[0..3].
Rigid3d ParsePose(const std::vector<std::string>& t, const std::vector<std::string>& q,
                  const std::string& file, int line) {
  double v[7];
  for (int k = 0; k < 7; ++k) {
    const std::string& text = k < 3 ? t[k] : q[k - 3];
    if (!ParseDouble(text, &v[k]))
      Fail(file, line, "", "value " + text + " is not a number");
  }
  const Eigen::Quaterniond rotation(v[6], v[3], v[4], v[5]);
  if (rotation.norm() < 1e-6) Fail(file, line, "", "zero quaternion");
  return Rigid3d(rotation.normalized(), Eigen::Vector3d(v[0], v[1], v[2]));
}

}  // namespace

std::string FormatTumTimestamp(TimestampNs t_ns) {
  char buf[64];
  // Sign and magnitude apart: -0.5 s has a whole part of 0 ("-0.500000000").
  const unsigned long long magnitude =
      t_ns < 0 ? 0ull - static_cast<unsigned long long>(t_ns) : t_ns;
  std::snprintf(buf, sizeof(buf), "%s%llu.%09llu", t_ns < 0 ? "-" : "",
                magnitude / kNsPerSecond, magnitude % kNsPerSecond);
  return buf;
}

std::string FormatTumPose(const StampedPose& p) {
  const Eigen::Quaterniond& q = p.world_from_cam.rotation;
  const Eigen::Vector3d& t = p.world_from_cam.translation;
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%s %.9f %.9f %.9f %.9f %.9f %.9f %.9f",
                FormatTumTimestamp(p.t_ns).c_str(), t.x(), t.y(), t.z(), q.x(), q.y(),
                q.z(), q.w());
  return buf;
}

void WriteTumTrajectory(const std::string& path, const std::vector<StampedPose>& poses,
                        const std::string& header) {
  std::string text = "# " + header + "\n";
  for (const StampedPose& p : poses) text += FormatTumPose(p) + "\n";
  WriteTextFile(path, text);
}

std::vector<StampedPose> ReadTumTrajectory(const std::string& path) {
  std::vector<StampedPose> poses;
  ForEachDataLine(path, [&](const std::vector<std::string>& f, int line_no) {
    if (f.size() != 8)
      Fail(path, line_no, "", "expected 8 values: t tx ty tz qx qy qz qw");
    const TimestampNs t_ns = ParseSecondsToNs(f[0], path, line_no);
    poses.push_back(
        {t_ns, ParsePose({f[1], f[2], f[3]}, {f[4], f[5], f[6], f[7]}, path, line_no)});
  });
  return poses;
}

std::vector<StampedPose> ReadEurocGroundTruth(const std::string& path,
                                              const Rigid3d& body_from_cam) {
  std::vector<StampedPose> poses;
  ForEachDataLine(path, [&](const std::vector<std::string>& f, int line_no) {
    if (f.size() < 8) {
      Fail(path, line_no, "",
           "expected at least 8 values: timestamp_ns, p_x p_y p_z, q_w q_x q_y q_z");
    }
    const TimestampNs t_ns = ParseNs(f[0], path, line_no);
    const Rigid3d world_from_body =
        ParsePose({f[1], f[2], f[3]}, {f[5], f[6], f[7], f[4]}, path, line_no);
    poses.push_back({t_ns, world_from_body * body_from_cam});
  });
  return poses;
}

namespace {

// PTI-Sim's segmentation masks: listed in segmentation.txt ("t path", TUM
// style); sequences written before that index existed name them
// segmentation/<t_ns>.png. Frames the index does not list have none.
void AttachSegmentation(const fs::path& root, Sequence* seq) {
  const fs::path index = root / "segmentation.txt";
  if (!fs::exists(index)) {
    for (SequenceFrame& frame : seq->frames) {
      const fs::path seg = root / "segmentation" / (std::to_string(frame.t_ns) + ".png");
      if (fs::exists(seg)) frame.segmentation_path = seg.string();
    }
    return;
  }
  std::map<TimestampNs, std::string> paths;
  const std::string index_path = index.string();
  ForEachDataLine(index_path, [&](const std::vector<std::string>& f, int line_no) {
    if (f.size() < 2) Fail(index_path, line_no, "", "expected 'timestamp path'");
    paths[ParseSecondsToNs(f[0], index_path, line_no)] = (root / f[1]).string();
  });
  for (SequenceFrame& frame : seq->frames) {
    const auto it = paths.find(frame.t_ns);
    if (it != paths.end()) frame.segmentation_path = it->second;
  }
}

// How a frame index gives its lines: "t path" with t in seconds (TUM's
// rgb.txt) or "t_ns,filename" (EuRoC's data.csv).
struct IndexFormat {
  std::string path;       // the index file
  fs::path image_folder;  // image paths are relative to it
  TimestampNs (*parse_time)(const std::string&, const std::string&, int);
  const char* line_form;  // for messages
};

// Reads a frame index; timestamps must increase strictly, line by line.
void ReadFrameIndex(const IndexFormat& format, Sequence* seq) {
  seq->index_path = format.path;
  ForEachDataLine(format.path, [&](const std::vector<std::string>& f, int line_no) {
    if (f.size() < 2) {
      Fail(format.path, line_no, "", std::string("expected ") + format.line_form);
    }
    SequenceFrame frame;
    frame.t_ns = format.parse_time(f[0], format.path, line_no);
    if (!seq->frames.empty() && frame.t_ns <= seq->frames.back().t_ns) {
      Fail(format.path, line_no, "timestamp",
           "'" + f[0] + "' is not after the previous frame's (line " +
               std::to_string(seq->frames.back().index_line) +
               "); frames must be in strictly increasing time");
    }
    frame.index_line = line_no;
    frame.image_path = (format.image_folder / f[1]).string();
    seq->frames.push_back(frame);
  });
}

// TUM: rgb.txt and groundtruth.txt in the root.
void ReadTumFrames(const fs::path& root, Sequence* seq) {
  ReadFrameIndex(
      {(root / "rgb.txt").string(), root, ParseSecondsToNs, "'timestamp path'"}, seq);
  seq->layout = "tum";
  if (fs::exists(root / "groundtruth.txt"))
    seq->groundtruth_path = (root / "groundtruth.txt").string();
}

// EuRoC: mav0/cam0/data.csv, images in mav0/cam0/data, the body's ground truth
// in mav0/state_groundtruth_estimate0/data.csv.
void ReadEurocFrames(const fs::path& root, Sequence* seq) {
  const fs::path cam = root / "mav0" / "cam0";
  ReadFrameIndex(
      {(cam / "data.csv").string(), cam / "data", ParseNs, "'timestamp_ns,filename'"},
      seq);
  seq->layout = "euroc";
  const fs::path gt = root / "mav0" / "state_groundtruth_estimate0" / "data.csv";
  if (fs::exists(gt)) seq->groundtruth_path = gt.string();
  if (fs::exists(cam / "sensor.yaml"))
    seq->body_from_cam = ReadEurocBodyFromCam((cam / "sensor.yaml").string());
}

}  // namespace

Sequence OpenSequence(const std::string& root_text,
                      const std::string& fallback_camera_yaml) {
  const fs::path root(root_text);
  if (!fs::is_directory(root)) Fail(root_text, 0, "", "not a folder");
  Sequence seq;
  seq.root = root_text;
  if (fs::exists(root / "rgb.txt")) {
    ReadTumFrames(root, &seq);
  } else if (fs::exists(root / "mav0" / "cam0" / "data.csv")) {
    ReadEurocFrames(root, &seq);
  } else {
    Fail(root_text, 0, "",
         "neither a TUM (rgb.txt) nor a EuRoC (mav0/cam0/data.csv) sequence");
  }
  if (seq.frames.empty()) Fail(root_text, 0, "", "the sequence has no frames");
  AttachSegmentation(root, &seq);
  const fs::path sensor = root / "mav0" / "cam0" / "sensor.yaml";
  if (fs::exists(root / "camera.yaml")) {
    seq.camera = ReadOrbSlamCameraYaml((root / "camera.yaml").string(), &seq.fps);
  } else if (fs::exists(sensor)) {
    seq.camera = ReadEurocSensorYaml(sensor.string(), &seq.fps);
  } else if (!fallback_camera_yaml.empty()) {
    seq.camera = ReadOrbSlamCameraYaml(fallback_camera_yaml, &seq.fps);
  } else {
    Fail(root_text, 0, "",
         "no camera.yaml or mav0/cam0/sensor.yaml; pass a camera settings file");
  }
  if (seq.fps <= 0 && seq.frames.size() > 1) {
    seq.fps = (seq.frames.size() - 1) * 1e9 /
              static_cast<double>(seq.frames.back().t_ns - seq.frames.front().t_ns);
  }
  if (fs::exists(root / "survey.csv")) seq.survey_path = (root / "survey.csv").string();
  if (fs::exists(root / "gnss.csv")) seq.gnss_path = (root / "gnss.csv").string();
  return seq;
}

std::vector<StampedPose> ReadSequenceGroundTruth(const Sequence& sequence) {
  if (sequence.groundtruth_path.empty()) return {};
  return sequence.layout == "euroc"
             ? ReadEurocGroundTruth(sequence.groundtruth_path, sequence.body_from_cam)
             : ReadTumTrajectory(sequence.groundtruth_path);
}

}  // namespace ptisim::slam
