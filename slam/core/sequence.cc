#include "slam/core/sequence.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>
#include <opencv2/core.hpp>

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

bool ParseDouble(const std::string& s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' && std::isfinite(*v);
}

// Timestamp in seconds as TUM writes it (text) to integer nanoseconds
// without a round trip through binary floating point for the integer part.
bool ParseSecondsToNs(const std::string& s, TimestampNs* t_ns) {
  double v = 0;
  if (!ParseDouble(s, &v)) return false;
  const size_t dot = s.find('.');
  if (dot == std::string::npos || s.find_first_of("eE") != std::string::npos) {
    *t_ns = SecondsToNs(v);
    return true;
  }
  const long long whole = std::atoll(s.substr(0, dot).c_str());
  std::string frac = s.substr(dot + 1);
  frac.resize(9, '0');
  *t_ns = whole * kNsPerSecond + (s[0] == '-' ? -1 : 1) * std::atoll(frac.c_str());
  return true;
}

}  // namespace

std::string FormatTumTimestamp(TimestampNs t_ns) {
  char buf[64];
  const long long whole = t_ns / kNsPerSecond, frac = t_ns % kNsPerSecond;
  std::snprintf(buf, sizeof(buf), "%lld.%09lld", whole, frac < 0 ? -frac : frac);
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
  std::istringstream in(ReadTextFile(path));
  std::vector<StampedPose> poses;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const std::vector<std::string> f = Fields(line);
    if (f.empty() || f[0][0] == '#') continue;
    if (f.size() != 8)
      Fail(path, line_no, "", "expected 8 values: t tx ty tz qx qy qz qw");
    StampedPose p;
    double v[7];
    if (!ParseSecondsToNs(f[0], &p.t_ns))
      Fail(path, line_no, "timestamp", "not a number");
    for (int k = 0; k < 7; ++k) {
      if (!ParseDouble(f[k + 1], &v[k]))
        Fail(path, line_no, "", "value " + f[k + 1] + " is not a number");
    }
    const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    if (q.norm() < 1e-6) Fail(path, line_no, "", "zero quaternion");
    p.world_from_cam = Rigid3d(q.normalized(), Eigen::Vector3d(v[0], v[1], v[2]));
    poses.push_back(p);
  }
  return poses;
}

void WriteOrbSlamCameraYaml(const std::string& path, const Camera& c, double fps) {
  char buf[1024];
  std::snprintf(
      buf, sizeof(buf),
      "%%YAML:1.0\n"
      "# Camera intrinsics written by PTI-Sim: pinhole with OpenCV radial-tangential\n"
      "# distortion, pixel (0, 0) at the centre of the top-left pixel; numbers\n"
      "# have 17 significant digits so that they read back bit for bit.\n"
      "Camera.type: \"PinHole\"\n"
      "Camera.fx: %.17g\nCamera.fy: %.17g\nCamera.cx: %.17g\nCamera.cy: %.17g\n"
      "Camera.k1: %.17g\nCamera.k2: %.17g\nCamera.p1: %.17g\nCamera.p2: "
      "%.17g\nCamera.k3: "
      "%.17g\n"
      "Camera.width: %d\nCamera.height: %d\nCamera.fps: %.6f\nCamera.RGB: 1\n",
      c.fx, c.fy, c.cx, c.cy, c.k1, c.k2, c.p1, c.p2, c.k3, c.width, c.height, fps);
  WriteTextFile(path, buf);
}

Camera ReadOrbSlamCameraYaml(const std::string& path, double* fps) {
  if (!fs::exists(path)) Fail(path, 0, "", "cannot open file");
  cv::FileStorage fsettings;
  try {
    fsettings.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    Fail(path, 0, "", std::string("cannot parse: ") + e.what());
  }
  if (!fsettings.isOpened()) Fail(path, 0, "", "cannot parse camera settings");
  // ORB-SLAM3 names the first camera Camera1.*; ORB-SLAM2 uses Camera.*.
  const std::string prefix = fsettings["Camera1.fx"].isNone() ? "Camera." : "Camera1.";
  const auto number = [&](const std::string& name, bool required, double fallback) {
    const cv::FileNode n = fsettings[prefix + name];
    if (n.isNone()) {
      if (required) Fail(path, 0, prefix + name, "required field is missing");
      return fallback;
    }
    if (!n.isReal() && !n.isInt()) Fail(path, 0, prefix + name, "expected a number");
    return static_cast<double>(n);
  };
  Camera c;
  c.fx = number("fx", true, 0);
  c.fy = number("fy", true, 0);
  c.cx = number("cx", true, 0);
  c.cy = number("cy", true, 0);
  c.k1 = number("k1", false, 0);
  c.k2 = number("k2", false, 0);
  c.p1 = number("p1", false, 0);
  c.p2 = number("p2", false, 0);
  c.k3 = number("k3", false, 0);
  c.width = static_cast<int>(number("width", false, 2 * c.cx + 1));
  c.height = static_cast<int>(number("height", false, 2 * c.cy + 1));
  if (fps) *fps = number("fps", false, 0.0);
  if (!c.Check()) Fail(path, 0, prefix + "fx", "invalid intrinsics");
  return c;
}

void WriteEurocSensorYaml(const std::string& path, const Camera& c, double fps) {
  char buf[1024];
  std::snprintf(
      buf, sizeof(buf),
      "%%YAML:1.0\n"
      "# Written by PTI-Sim. The body frame is the camera: T_BS is identity.\n"
      "sensor_type: camera\ncomment: PTI-Sim rendered camera\n"
      "T_BS:\n  cols: 4\n  rows: 4\n  data: [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0,\n"
      "         0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]\n"
      "rate_hz: %.6f\nresolution: [%d, %d]\ncamera_model: pinhole\n"
      "intrinsics: [%.17g, %.17g, %.17g, %.17g]\ndistortion_model: radial-tangential\n"
      "distortion_coefficients: [%.17g, %.17g, %.17g, %.17g]\n",
      fps, c.width, c.height, c.fx, c.fy, c.cx, c.cy, c.k1, c.k2, c.p1, c.p2);
  WriteTextFile(path, buf);
}

Camera ReadEurocSensorYaml(const std::string& path, double* fps) {
  std::string text = ReadTextFile(path);
  // yaml-cpp does not accept OpenCV's "%YAML:1.0" directive.
  if (text.rfind("%YAML", 0) == 0) text = text.substr(text.find('\n') + 1);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    Fail(path, e.mark.line + 2, "", "YAML syntax error: " + e.msg);
  }
  const auto numbers = [&](const char* key, size_t n) {
    const YAML::Node node = root[key];
    if (!node || !node.IsSequence() || node.size() < n)
      Fail(path, 0, key, "expected a list of numbers");
    std::vector<double> v;
    for (size_t i = 0; i < n; ++i) v.push_back(node[i].as<double>());
    return v;
  };
  Camera c;
  const std::vector<double> k = numbers("intrinsics", 4);
  c.fx = k[0];
  c.fy = k[1];
  c.cx = k[2];
  c.cy = k[3];
  const std::vector<double> d = numbers("distortion_coefficients", 4);
  c.k1 = d[0];
  c.k2 = d[1];
  c.p1 = d[2];
  c.p2 = d[3];
  const std::vector<double> r = numbers("resolution", 2);
  c.width = static_cast<int>(r[0]);
  c.height = static_cast<int>(r[1]);
  if (fps) *fps = root["rate_hz"] ? root["rate_hz"].as<double>() : 0.0;
  if (!c.Check()) Fail(path, 0, "intrinsics", "invalid intrinsics");
  return c;
}

namespace {

// PTI-Sim writes segmentation masks as segmentation/<t_ns>.png.
void AttachSegmentation(const fs::path& root, SequenceFrame* frame) {
  const fs::path seg = root / "segmentation" / (std::to_string(frame->t_ns) + ".png");
  if (fs::exists(seg)) frame->segmentation_path = seg.string();
}

// Reads TUM's rgb.txt: "t rgb/t.png" lines.
void ReadTumFrames(const fs::path& root, Sequence* seq) {
  const std::string index = (root / "rgb.txt").string();
  std::istringstream in(ReadTextFile(index));
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const std::vector<std::string> f = Fields(line);
    if (f.empty() || f[0][0] == '#') continue;
    SequenceFrame frame;
    if (f.size() < 2 || !ParseSecondsToNs(f[0], &frame.t_ns)) {
      Fail(index, line_no, "", "expected 'timestamp path'");
    }
    frame.image_path = (root / f[1]).string();
    AttachSegmentation(root, &frame);
    seq->frames.push_back(frame);
  }
  seq->layout = "tum";
  if (fs::exists(root / "groundtruth.txt"))
    seq->groundtruth_path = (root / "groundtruth.txt").string();
}

// Reads EuRoC's mav0/cam0/data.csv: "t_ns,filename" lines.
void ReadEurocFrames(const fs::path& root, Sequence* seq) {
  const fs::path cam = root / "mav0" / "cam0";
  const std::string index = (cam / "data.csv").string();
  std::istringstream in(ReadTextFile(index));
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const std::vector<std::string> f = Fields(line);
    if (f.empty() || f[0][0] == '#') continue;
    SequenceFrame frame;
    char* end = nullptr;
    frame.t_ns = std::strtoll(f[0].c_str(), &end, 10);
    if (f.size() < 2 || *end != '\0')
      Fail(index, line_no, "", "expected 'timestamp_ns,filename'");
    frame.image_path = (cam / "data" / f[1]).string();
    AttachSegmentation(root, &frame);
    seq->frames.push_back(frame);
  }
  seq->layout = "euroc";
  const fs::path gt = root / "mav0" / "state_groundtruth_estimate0" / "data.csv";
  if (fs::exists(gt)) seq->groundtruth_path = gt.string();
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
  return seq;
}

}  // namespace ptisim::slam
