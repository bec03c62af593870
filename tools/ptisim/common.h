#pragma once
// Shared pieces of the ptisim subcommands: locating built-in data, option
// parsing helpers, loading a scene, writing one rendered frame.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Core>

#include "sim/render/frame.h"
#include "sim/render/renderer.h"
#include "sim/scene/scene.h"
#include "sim/scene/scene_spec.h"
#include "sim/segmenter/segmenter.h"
#include "sim/sensors/gnss.h"
#include "slam/core/camera.h"
#include "slam/core/yaml_reader.h"
#include "slam/pipeline/system.h"

namespace ptisim::tools {

// Path of a file the user named, or of a built-in one (scenes/..., relative
// to the source tree) when the name does not exist as given.
std::string ResolveDataPath(const std::string& path);
// The default scene file.
std::string DefaultScenePath();

// A CLI11 check: a finite number in [min, max], with the unit in the message
// (CLI::Range lets NaN through).
CLI::Validator FiniteRange(double min, double max, const std::string& unit = "");
// A CLI11 check for seeds: a whole number in [0, 2^64) ("-1" would wrap).
extern const CLI::Validator kSeedCheck;

// One definition of each flag that several commands take: its name, check
// and help. `value` is the option's own type, or a std::string where a
// command passes the flag on to every `ptisim run` job (sweep, stress,
// campaign), so the job's value is checked before any job starts.
template <typename T>
CLI::Option* AddHfovFlag(CLI::App* app, T* value) {
  return app->add_option("--hfov-deg,--hfov", *value, "horizontal field of view, degrees")
      ->check(FiniteRange(5.0, 170.0, "deg"));
}
template <typename T>
CLI::Option* AddSppFlag(CLI::App* app, T* value) {
  return app
      ->add_option("--spp", *value,
                   "samples per pixel: anti-aliasing, and in a flight motion blur")
      ->check(CLI::Range(1, 256));
}
template <typename T>
CLI::Option* AddSegmenterFlag(CLI::App* app, T* value) {
  return app->add_option("--segmenter", *value, "simulated segmenter profile")
      ->check(CLI::IsMember(sim::SimulatedSegmenter::ProfileNames()));
}
template <typename T>
CLI::Option* AddGnssFlag(CLI::App* app, T* value) {
  return app
      ->add_option("--gnss", *value,
                   "GNSS receiver profile: gnss.csv, and Table 2's GPS rows")
      ->check(CLI::IsMember(sim::GnssProfileNames()));
}
inline CLI::Option* AddRenderInTurnFlag(CLI::App* app, bool* flag) {
  return app->add_flag(
      "--render-in-turn", *flag,
      "render each frame in the SLAM's thread instead of ahead on a thread "
      "of its own (slower; per-module times without the contention)");
}
template <typename T>
CLI::Option* AddModeFlag(CLI::App* app, T* value) {
  return app->add_option("--mode", *value, "pipeline mode: lockstep is deterministic")
      ->check(CLI::IsMember(slam::PipelineModeNames()));
}

// Parses "WxH" (e.g. 640x480); throws InputError naming `option`.
void ParseSize(const std::string& text, const std::string& option, int* width,
               int* height);
// The largest magnitude ParseNumbers accepts by default: positions within
// 100 km of the tower (beyond, float rays lose the scene), angles in degrees.
inline constexpr double kMaxCoordinate = 1e5;
// Parses N whitespace- or comma-separated numbers, each of magnitude at most
// `max_abs`; throws naming `option`.
std::vector<double> ParseNumbers(const std::string& text, const std::string& option,
                                 size_t n, double max_abs = kMaxCoordinate);
// `value` through a printf `format` with one double ("%.2f").
std::string Fmt(const char* format, double value);
// Parses all --set options.
std::vector<slam::YamlOverride> ParseOverrides(const std::vector<std::string>& sets);
// The --set prefixes read by what a command loads: a scene; a simulated
// flight (scene, plan, lighting); a flight and the SLAM; the SLAM alone.
extern const std::vector<std::string> kSceneSetPrefixes;
extern const std::vector<std::string> kFlightSetPrefixes;
extern const std::vector<std::string> kRunSetPrefixes;
extern const std::vector<std::string> kSlamSetPrefixes;
// Throws InputError for a --set that no input of the command reads.
void CheckSets(const std::vector<std::string>& sets,
               const std::vector<std::string>& prefixes);

// Options shared by commands that load a scene.
struct SceneOptions {
  std::string scene;              // scene YAML path
  bool scene_given = false;       // --scene was on the command line
  uint64_t seed = 1;              // the run's one seed
  std::vector<std::string> sets;  // --set key=value
  void AddTo(CLI::App* app);
};
// Options shared by commands that render: image size, optics, quality, sun.
struct RenderCliOptions {
  std::string size = "640x480";  // WxH
  double hfov_deg = 78.0;        // horizontal field of view
  int samples_per_pixel = 1;     // anti-aliasing samples
  bool no_shadows = false;
  int specular_bounces = 1;
  std::string sun = "135 45";  // azimuth (clockwise from north) and elevation, degrees
  void AddTo(CLI::App* app);
  slam::Camera MakeCamera() const;
};

// Loads and builds the scene, printing a one-line summary to stderr.
sim::Scene LoadScene(const SceneOptions& options);
// Builds the scene of `spec`, printing the same summary.
sim::Scene BuildSceneLogged(const sim::SceneSpec& spec, uint64_t seed);

// Writes every layer of a rendered frame into `dir` with prefix `stem`:
// rgb.png, gray.png, depth.exr, depth.png (TUM 16-bit, 5000/m), instance.png
// (16-bit), class.png, saturated.png, glint.png, and a colour class overlay.
void WriteFrameLayers(const sim::RenderedFrame& frame, const std::string& dir,
                      const std::string& stem);

// Renderer options from the command line; the seed is the run's seed.
sim::Renderer::Options MakeRendererOptions(const RenderCliOptions& cli, uint64_t seed);
// Sun and sky with the sun at the --sun azimuth and elevation.
sim::SunSky MakeSunSky(const RenderCliOptions& cli);

// Checks a `ptisim run` command line (its words without --out) as the
// command would, without rendering: options, --set keys, and every input
// file with the overrides applied. Throws InputError.
void CheckRunArguments(const std::vector<std::string>& args);

// Adds one subcommand each.
void AddSnapshotCommand(CLI::App* app);
void AddViewsCommand(CLI::App* app);
void AddExportGltfCommand(CLI::App* app);
void AddObjectsCommand(CLI::App* app);
void AddRenderCommand(CLI::App* app);
void AddEvalCommand(CLI::App* app);
void AddVocabCommand(CLI::App* app);
void AddSlamCommand(CLI::App* app);
void AddRunCommand(CLI::App* app);
void AddBenchCommand(CLI::App* app);   // run + the Table 8 layout
void AddSweepCommands(CLI::App* app);  // sweep, stress, merge
void AddDocsCommand(CLI::App* app);    // docs cli (docs/cli.md)

}  // namespace ptisim::tools
