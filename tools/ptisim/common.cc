#include "tools/ptisim/common.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "sim/scene/scene_builder.h"
#include "sim/scene/scene_spec.h"
#include "slam/core/error.h"
#include "slam/core/image_io.h"

#ifndef PTISIM_SOURCE_DIR
#define PTISIM_SOURCE_DIR "."
#endif

namespace fs = std::filesystem;

namespace ptisim::tools {

std::string ResolveDataPath(const std::string& path) {
  if (fs::exists(path) || fs::path(path).is_absolute()) return path;
  const fs::path built_in = fs::path(PTISIM_SOURCE_DIR) / path;
  return fs::exists(built_in) ? built_in.string() : path;
}

std::string DefaultScenePath() {
  return ResolveDataPath("scenes/miniature_t_tower.yaml");
}

CLI::Validator FiniteRange(double min, double max, const std::string& unit) {
  const std::string range = "[" + Fmt("%g", min) + ", " + Fmt("%g", max) + "]" +
                            (unit.empty() ? "" : " " + unit);
  return CLI::Validator(
      [min, max, range](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !std::isfinite(v) || v < min ||
            v > max)
          return "expected a number in " + range + ", got '" + text + "'";
        return "";
      },
      "NUMBER in " + range);
}

const CLI::Validator kSeedCheck(
    [](std::string& text) -> std::string {
      uint64_t value = 0;
      const char* end = text.data() + text.size();
      const auto [at, error] = std::from_chars(text.data(), end, value);
      if (text.empty() || error != std::errc() || at != end)
        return "expected a whole number in [0, 2^64), got '" + text + "'";
      return "";
    },
    "SEED >= 0");

void ParseSize(const std::string& text, const std::string& option, int* width,
               int* height) {
  // Render buffers and the images written from them: about 111 bytes a pixel
  // measured (peak RSS of `ptisim render --frames 3`, 1024x1024 against
  // 2048x2048). The budget keeps a frame's buffers within 4 GiB.
  constexpr double kBytesPerPixel = 112.0, kMaxBytes = 4.0 * (1 << 30);
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 ||
      (x != 'x' && x != 'X') || w < 16 || h < 16 || w > 16384 || h > 16384) {
    throw slam::InputError(
        slam::InputLocation{option, 0, 0, ""},
        "expected WIDTHxHEIGHT between 16 and 16384, e.g. 640x480, got '" + text + "'");
  }
  const double bytes = kBytesPerPixel * w * h;
  if (bytes > kMaxBytes) {
    throw slam::InputError(slam::InputLocation{option, 0, 0, ""},
                           text + " would need about " + Fmt("%.1f", bytes / (1 << 30)) +
                               " GiB of render buffers (" + Fmt("%.0f", kBytesPerPixel) +
                               " bytes a pixel); the limit is " +
                               Fmt("%.0f", kMaxBytes / (1 << 30)) + " GiB, " +
                               Fmt("%.0f", kMaxBytes / kBytesPerPixel) +
                               " pixels (7680x4320 fits)");
  }
  *width = w;
  *height = h;
}

std::vector<double> ParseNumbers(const std::string& text, const std::string& option,
                                 size_t n, double max_abs) {
  std::string s = text;
  for (char& c : s) {
    if (c == ',') c = ' ';
  }
  std::istringstream in(s);
  std::vector<double> values;
  double v = 0;
  while (in >> v) values.push_back(v);
  if (!in.eof() || values.size() != n) {
    throw slam::InputError(
        slam::InputLocation{option, 0, 0, ""},
        "expected " + std::to_string(n) + " numbers, got '" + text + "'");
  }
  for (double v : values) {
    if (!(std::abs(v) <= max_abs)) {
      throw slam::InputError(slam::InputLocation{option, 0, 0, ""},
                             "each number must lie in [" + Fmt("%g", -max_abs) + ", " +
                                 Fmt("%g", max_abs) + "], got '" + text + "'");
    }
  }
  return values;
}

std::string Fmt(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

std::vector<slam::YamlOverride> ParseOverrides(const std::vector<std::string>& sets) {
  std::vector<slam::YamlOverride> out;
  for (const std::string& s : sets) out.push_back(slam::ParseOverride(s));
  return out;
}

const std::vector<std::string> kSceneSetPrefixes = {"scene."};
const std::vector<std::string> kFlightSetPrefixes = {"scene.", "plan.", "lighting."};
const std::vector<std::string> kRunSetPrefixes = {"scene.", "plan.", "lighting.",
                                                  "slam."};
const std::vector<std::string> kSlamSetPrefixes = {"slam."};

void CheckSets(const std::vector<std::string>& sets,
               const std::vector<std::string>& prefixes) {
  slam::CheckOverridePrefixes(ParseOverrides(sets), prefixes);
}

void SceneOptions::AddTo(CLI::App* app) {
  scene = DefaultScenePath();
  app->add_option("--scene", scene, "scene YAML file (built-in: scenes/*.yaml)")
      ->capture_default_str()
      ->each([this](const std::string&) { scene_given = true; });
  app->add_option("--seed", seed, "the run's seed: textures, clutter, noise")
      ->check(kSeedCheck)
      ->capture_default_str();
  app->add_option(
      "--set", sets,
      "override a YAML field, e.g. --set scene.tower.body_height_m=2.5 (repeatable)");
}

sim::Scene LoadScene(const SceneOptions& options) {
  return BuildSceneLogged(
      sim::LoadSceneSpec(ResolveDataPath(options.scene), ParseOverrides(options.sets)),
      options.seed);
}

sim::Scene BuildSceneLogged(const sim::SceneSpec& spec, uint64_t seed) {
  sim::Scene scene = sim::BuildScene(spec, seed);
  std::fprintf(stderr,
               "scene %s: %zu meshes, %zu triangles, %zu components, %zu textures\n",
               scene.name.c_str(), scene.meshes.size(), scene.TriangleCount(),
               scene.components.size(), scene.textures.size());
  return scene;
}

void RenderCliOptions::AddTo(CLI::App* app) {
  app->add_option("--size", size, "image size WxH")->capture_default_str();
  AddHfovFlag(app, &hfov_deg)->capture_default_str();
  AddSppFlag(app, &samples_per_pixel)->capture_default_str();
  app->add_flag("--no-shadows", no_shadows, "skip sun shadow rays");
  app->add_option("--bounces", specular_bounces, "specular bounces (0 or 1)")
      ->check(CLI::Range(0, 1))
      ->capture_default_str();
  app->add_option("--sun", sun, "sun azimuth and elevation, degrees: \"AZ EL\"")
      ->capture_default_str();
}

slam::Camera RenderCliOptions::MakeCamera() const {
  int w = 0, h = 0;
  ParseSize(size, "--size", &w, &h);
  return slam::Camera::FromFov(w, h, hfov_deg);
}

sim::Renderer::Options MakeRendererOptions(const RenderCliOptions& cli, uint64_t seed) {
  sim::Renderer::Options o;
  o.samples_per_pixel = cli.samples_per_pixel;
  o.shadows = !cli.no_shadows;
  o.specular_bounces = cli.specular_bounces;
  o.seed = seed;
  return o;
}

sim::SunSky MakeSunSky(const RenderCliOptions& cli) {
  const std::vector<double> az_el = ParseNumbers(cli.sun, "--sun", 2);
  if (az_el[1] < -10.0 || az_el[1] > 90.0) {
    throw slam::InputError(slam::InputLocation{"--sun", 0, 0, ""},
                           "elevation must be in [-10, 90] degrees");
  }
  sim::SunSky sky;
  sky.sun_direction = sim::SunDirectionFromAzEl(az_el[0], az_el[1]);
  return sky;
}

namespace {

// A fixed colour per class for the overlay (RGB).
cv::Vec3b ClassColour(uint8_t c) {
  static const cv::Vec3b kColours[] = {{70, 130, 220}, {255, 60, 40},  {230, 200, 40},
                                       {160, 60, 220}, {40, 220, 120}, {120, 120, 120},
                                       {90, 70, 50}};
  return c < 7 ? kColours[c] : cv::Vec3b(255, 255, 255);
}

}  // namespace

void WriteFrameLayers(const sim::RenderedFrame& f, const std::string& dir,
                      const std::string& stem) {
  const auto p = [&](const std::string& name) {
    return (fs::path(dir) / (stem + name)).string();
  };
  slam::WriteImage(p("rgb.png"), f.rgb);
  slam::WriteImage(p("gray.png"), f.gray);
  slam::WriteImage(p("depth.exr"), f.depth);
  slam::WriteDepthPng16(p("depth.png"), f.depth);
  slam::WriteImage(p("instance.png"), f.instance);
  slam::WriteImage(p("class.png"), f.object_class);
  slam::WriteImage(p("saturated.png"), f.saturated);
  slam::WriteImage(p("glint.png"), f.glint);
  cv::Mat overlay = f.rgb.clone();
  for (int y = 0; y < overlay.rows; ++y) {
    for (int x = 0; x < overlay.cols; ++x) {
      const uint8_t c = f.object_class.at<uint8_t>(y, x);
      if (c == 0 || c == 5 || c == 6) continue;  // sky, ground, background stay as imaged
      overlay.at<cv::Vec3b>(y, x) =
          0.4 * overlay.at<cv::Vec3b>(y, x) + 0.6 * ClassColour(c);
    }
  }
  slam::WriteImage(p("class_overlay.png"), overlay);
}

}  // namespace ptisim::tools
