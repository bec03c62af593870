#include "slam/core/camera_yaml.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <opencv2/core.hpp>

#include "slam/core/error.h"
#include "slam/core/text_file.h"

namespace ptisim::slam {
namespace {

[[noreturn]] void FailAt(const std::string& file, int line, const std::string& field,
                         const std::string& what) {
  throw InputError(InputLocation{file, line, 0, field}, what);
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

const char kModelHelp[] =
    "; PTI-SLAM implements pinhole cameras with radial-tangential distortion only";

// A width or height: an integer in [1, kMaxCameraSidePx].
int CheckSide(double v, const std::function<void(const std::string&)>& fail) {
  if (!(v >= 1 && v <= kMaxCameraSidePx && v == std::floor(v))) {
    fail("must be an integer in [1, " + std::to_string(kMaxCameraSidePx) + "] pixels");
  }
  return static_cast<int>(v);
}

// 1-based line of the first line of `text` that starts (after blanks) with
// `key` and a colon; 0 when none. cv::FileStorage gives no line numbers.
int LineOfKey(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const size_t first = line.find_first_not_of(" \t");
    if (first != std::string::npos && line.compare(first, key.size(), key) == 0 &&
        line.find_first_not_of(" \t", first + key.size()) == line.find(':', first)) {
      return line_no;
    }
  }
  return 0;
}

// ORB-SLAM3 names the model in Camera.type; ORB-SLAM2 files have none (pinhole).
void CheckOrbSlamModel(const cv::FileStorage& settings, const std::string& text,
                       const std::string& path) {
  const cv::FileNode type = settings["Camera.type"];
  if (type.isNone()) return;
  const std::string name = type.isString() ? type.string() : "";
  if (Lower(name) != "pinhole") {
    FailAt(path, LineOfKey(text, "Camera.type"), "Camera.type",
           "camera model '" + name + "' is not implemented" + kModelHelp +
               " (Camera.type: \"PinHole\")");
  }
}

// `v` with 17 significant digits, always with a decimal point or an exponent:
// cv::FileStorage reads "0" or "320" as an integer, which ORB-SLAM refuses
// where it wants a real.
std::string Real(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

// The lines both ORB-SLAM layouts share after the intrinsics: size, RGB
// order, the extractor and the viewer. Images are 8-bit RGB PNGs; cv::imread,
// which ORB-SLAM's examples use, gives them in BGR order, hence Camera.RGB 0.
// The viewer values are the ones of ORB-SLAM's own TUM and EuRoC files.
std::string SharedOrbSlamLines(const Camera& c, const OrbSlamExtractorSettings& orb) {
  std::string s;
  s += "Camera.width: " + std::to_string(c.width) + "\n";
  s += "Camera.height: " + std::to_string(c.height) + "\n";
  s += "# Colour order of the images as cv::imread returns them (0: BGR, 1: RGB).\n";
  s += "Camera.RGB: 0\n";
  s += "ORBextractor.nFeatures: " + std::to_string(orb.features) + "\n";
  s += "ORBextractor.scaleFactor: " + Real(orb.scale_factor) + "\n";
  s += "ORBextractor.nLevels: " + std::to_string(orb.levels) + "\n";
  s += "ORBextractor.iniThFAST: " + std::to_string(orb.ini_fast) + "\n";
  s += "ORBextractor.minThFAST: " + std::to_string(orb.min_fast) + "\n";
  s += "Viewer.KeyFrameSize: 0.05\nViewer.KeyFrameLineWidth: 1.0\n"
       "Viewer.GraphLineWidth: 0.9\nViewer.PointSize: 2.0\nViewer.CameraSize: 0.08\n"
       "Viewer.CameraLineWidth: 3.0\nViewer.ViewpointX: 0.0\nViewer.ViewpointY: -0.7\n"
       "Viewer.ViewpointZ: -1.8\nViewer.ViewpointF: 500.0\n";
  return s;
}

// The intrinsics as `prefix`fx ... `prefix`k3, reals.
std::string IntrinsicsLines(const Camera& c, const std::string& prefix) {
  const std::pair<const char*, double> values[] = {
      {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy}, {"k1", c.k1},
      {"k2", c.k2}, {"p1", c.p1}, {"p2", c.p2}, {"k3", c.k3}};
  std::string s;
  for (const auto& [name, v] : values) s += prefix + name + ": " + Real(v) + "\n";
  return s;
}

const char kOrbSlamHeader[] =
    "%YAML:1.0\n"
    "# Camera settings written by PTI-Sim: pinhole with OpenCV radial-tangential\n"
    "# distortion, pixel (0, 0) at the centre of the top-left pixel; numbers\n"
    "# have 17 significant digits so that they read back bit for bit.\n";

}  // namespace

void WriteOrbSlamCameraYaml(const std::string& path, const Camera& c, double fps,
                            const OrbSlamExtractorSettings& orb) {
  std::string s = kOrbSlamHeader;
  s += "# Layout of ORB-SLAM2, and of ORB-SLAM3 without File.version\n";
  s += "# (camera_orbslam3.yaml has ORB-SLAM3's v1.0 layout).\n";
  s += "Camera.type: \"PinHole\"\n";
  s += IntrinsicsLines(c, "Camera.");
  s += "Camera.fps: " + Real(fps) + "\n";
  s += SharedOrbSlamLines(c, orb);
  WriteTextFile(path, s);
}

void WriteOrbSlam3CameraYaml(const std::string& path, const Camera& c, double fps,
                             const OrbSlamExtractorSettings& orb,
                             const OrbSlamImuSettings* imu) {
  std::string s = kOrbSlamHeader;
  s += "# ORB-SLAM3's v1.0 layout; Camera.fps is an integer there (the rate rounded).\n";
  s += "File.version: \"1.0\"\n";
  s += "Camera.type: \"PinHole\"\n";
  s += IntrinsicsLines(c, "Camera1.");
  s += "Camera.fps: " + std::to_string(std::max(1L, std::lround(fps))) + "\n";
  s += SharedOrbSlamLines(c, orb);
  if (imu) {
    s += "# The simulated IMU, for ORB-SLAM3's monocular-inertial examples.\n";
    s += "IMU.NoiseGyro: " + Real(imu->noise_gyro) + "\n";
    s += "IMU.NoiseAcc: " + Real(imu->noise_acc) + "\n";
    s += "IMU.GyroWalk: " + Real(imu->gyro_walk) + "\n";
    s += "IMU.AccWalk: " + Real(imu->acc_walk) + "\n";
    s += "IMU.Frequency: " + Real(imu->frequency) + "\n";
    const Eigen::Matrix3d r = imu->imu_from_cam.rotation.toRotationMatrix();
    const Eigen::Vector3d& t = imu->imu_from_cam.translation;
    s += "IMU.T_b_c1: !!opencv-matrix\n  rows: 4\n  cols: 4\n  dt: f\n  data: [";
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        const double v = i < 3 ? (j < 3 ? r(i, j) : t[i]) : (j < 3 ? 0.0 : 1.0);
        s += Real(v) + (i == 3 && j == 3 ? "]\n" : ", ");
      }
    }
  }
  WriteTextFile(path, s);
}

Camera ReadOrbSlamCameraYaml(const std::string& path, double* fps) {
  const std::string text = ReadTextFile(path);  // refuses FIFOs, devices, folders
  cv::FileStorage settings;
  try {
    settings.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    FailAt(path, 0, "", std::string("cannot parse: ") + e.what());
  }
  if (!settings.isOpened()) FailAt(path, 0, "", "cannot parse camera settings");
  // FileStorage asserts (cv::Exception) when a field is looked up in a list
  // or a scalar: the fuzzer's "[640, 480]:" at the top level.
  if (!settings.root().isMap()) {
    FailAt(path, 0, "",
           "the top level must be a mapping of Camera.* fields (ORB-SLAM2/3 settings)");
  }
  CheckOrbSlamModel(settings, text, path);
  // ORB-SLAM3's v1.0 layout names the first camera's intrinsics Camera1.*;
  // ORB-SLAM2 uses Camera.*. The size and rate are Camera.* in both.
  const std::string lens = settings["Camera1.fx"].isNone() ? "Camera." : "Camera1.";
  const auto failer = [&](const std::string& key) {
    return [&path, &text, key](const std::string& what) {
      FailAt(path, LineOfKey(text, key), key, what);
    };
  };
  const auto number = [&](const std::string& key, bool required, double fallback) {
    const cv::FileNode n = settings[key];
    if (n.isNone()) {
      if (required) failer(key)("required field is missing");
      return fallback;
    }
    if (!n.isReal() && !n.isInt()) failer(key)("expected a number");
    const double v = static_cast<double>(n);
    if (!std::isfinite(v)) failer(key)("must be finite");
    return v;
  };
  Camera c;
  c.fx = number(lens + "fx", true, 0);
  c.fy = number(lens + "fy", true, 0);
  c.cx = number(lens + "cx", true, 0);
  c.cy = number(lens + "cy", true, 0);
  c.k1 = number(lens + "k1", false, 0);
  c.k2 = number(lens + "k2", false, 0);
  c.p1 = number(lens + "p1", false, 0);
  c.p2 = number(lens + "p2", false, 0);
  c.k3 = number(lens + "k3", false, 0);
  // Without a size, the principal point is taken as the image centre.
  c.width = CheckSide(number("Camera.width", false, std::floor(2 * c.cx + 1)),
                      failer("Camera.width"));
  c.height = CheckSide(number("Camera.height", false, std::floor(2 * c.cy + 1)),
                       failer("Camera.height"));
  const double rate = number("Camera.fps", false, 0.0);
  if (rate < 0) failer("Camera.fps")("must not be negative");
  if (fps) *fps = rate;
  if (!c.Check()) failer(lens + "fx")("invalid intrinsics");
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

namespace {

// EuRoC's sensor.yaml, parsed, with what messages need to name a line.
class SensorYaml {
 public:
  explicit SensorYaml(const std::string& path) : path_(path) {
    std::string text = ReadTextFile(path);
    // yaml-cpp does not accept OpenCV's "%YAML:1.0" directive.
    if (text.rfind("%YAML", 0) == 0) {
      text = text.substr(text.find('\n') + 1);
      line_offset_ = 2;
    }
    try {
      root_ = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      FailAt(path_, e.mark.line + line_offset_, "", "YAML syntax error: " + e.msg);
    }
    if (root_ && !root_.IsMap()) Fail(root_, "", "expected a map of settings");
  }

  const YAML::Node& root() const { return root_; }

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key,
                         const std::string& what) const {
    const int line = node && node.Mark().line >= 0 ? node.Mark().line + line_offset_ : 0;
    FailAt(path_, line, key, what);
  }

  // The finite number at `node` (named `key`).
  double Number(const YAML::Node& node, const std::string& key) const {
    double v = 0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      Fail(node, key, "expected a number");
    }
    if (!std::isfinite(v)) Fail(node, key, "must be finite");
    return v;
  }

  // The first `n` numbers of the list `key` (it must have at least n).
  std::vector<double> Numbers(const std::string& key, size_t n) const {
    const YAML::Node node = root_[key];
    if (!node || !node.IsSequence() || node.size() < n) {
      Fail(node ? node : root_, key,
           "expected a list of " + std::to_string(n) + " numbers");
    }
    std::vector<double> v;
    for (size_t i = 0; i < n; ++i) v.push_back(Number(node[i], key));
    return v;
  }

  // Refuses `key` unless it is absent or one of `accepted` (case-insensitive).
  void CheckName(const std::string& key, const std::vector<std::string>& accepted) const {
    const YAML::Node node = root_[key];
    if (!node) return;
    const std::string name = node.IsScalar() ? node.Scalar() : "";
    for (const std::string& a : accepted) {
      if (Lower(name) == a) return;
    }
    Fail(node, key, "'" + name + "' is not implemented" + kModelHelp);
  }

 private:
  std::string path_;
  YAML::Node root_;
  int line_offset_ = 1;  // yaml-cpp counts lines from 0
};

}  // namespace

Camera ReadEurocSensorYaml(const std::string& path, double* fps) {
  const SensorYaml yaml(path);
  yaml.CheckName("camera_model", {"pinhole"});
  yaml.CheckName("distortion_model", {"radial-tangential", "radtan"});
  Camera c;
  const std::vector<double> k = yaml.Numbers("intrinsics", 4);
  c.fx = k[0];
  c.fy = k[1];
  c.cx = k[2];
  c.cy = k[3];
  const std::vector<double> d = yaml.Numbers("distortion_coefficients", 4);
  c.k1 = d[0];
  c.k2 = d[1];
  c.p1 = d[2];
  c.p2 = d[3];
  const YAML::Node resolution = yaml.root()["resolution"];
  const std::vector<double> r = yaml.Numbers("resolution", 2);
  const auto side_fail = [&](const std::string& what) {
    yaml.Fail(resolution, "resolution", what);
  };
  c.width = CheckSide(r[0], side_fail);
  c.height = CheckSide(r[1], side_fail);
  const YAML::Node rate = yaml.root()["rate_hz"];
  const double rate_hz = rate ? yaml.Number(rate, "rate_hz") : 0.0;
  if (rate_hz < 0) yaml.Fail(rate, "rate_hz", "must not be negative");
  if (fps) *fps = rate_hz;
  if (!c.Check())
    yaml.Fail(yaml.root()["intrinsics"], "intrinsics", "invalid intrinsics");
  return c;
}

Rigid3d ReadEurocBodyFromCam(const std::string& path) {
  const SensorYaml yaml(path);
  const YAML::Node t_bs = yaml.root()["T_BS"];
  if (!t_bs) return Rigid3d();
  const YAML::Node data = t_bs.IsMap() ? t_bs["data"] : YAML::Node();
  if (!data || !data.IsSequence() || data.size() != 16) {
    yaml.Fail(t_bs, "T_BS.data", "expected a 4x4 matrix: 16 numbers, row by row");
  }
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = yaml.Number(data[i], "T_BS.data");
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  // A rigid transform: orthonormal rotation (EuRoC prints 16 digits), last row 0 0 0 1.
  if (!(r.transpose() * r).isIdentity(1e-6) || r.determinant() < 0 ||
      (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    yaml.Fail(data, "T_BS.data", "not a rigid transform (rotation and translation)");
  }
  return Rigid3d(r, m.topRightCorner<3, 1>());
}

}  // namespace ptisim::slam
