// fuzz_seeds OUT: writes seeds for the fuzz targets that have no shipped
// files to start from into OUT/TARGET/ (tools/fuzz adds the shipped scenes,
// plans, lighting and SLAM settings itself). Each seed comes from the
// project's own writer (ExportGlb, Vocabulary::Save, the sequence and
// trajectory writers, the sweep manifest), so seeds follow the formats as
// they change, and each is read back the way its fuzz target reads it: a
// writer and reader that drift apart fail here instead of leaving the fuzzer
// to start from inputs that are refused at the first byte.

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "sim/scene/gltf_io.h"
#include "sim/scene/scene.h"
#include "slam/bow/vocabulary.h"
#include "slam/core/camera.h"
#include "slam/core/gnss.h"
#include "slam/core/sequence.h"
#include "slam/core/text_file.h"
#include "tests/fuzz/fuzz_util.h"
#include "tests/testing/synthetic_scenes.h"
#include "tools/ptisim/sweep.h"

namespace ptisim::fuzz {
namespace {

// Writes one seed and returns where.
std::string Seed(const std::string& out, const std::string& target,
                 const std::string& name, const std::string& bytes) {
  const std::string path = out + "/" + target + "/" + name;
  WriteFileOrDie(path, bytes);
  return path;
}

// A file some writer made in the scratch folder, as bytes.
std::string Written(const std::string& path) { return slam::ReadTextFile(path); }

void Expect(bool ok, const std::string& what) {
  if (!ok) throw std::runtime_error("seed check failed: " + what);
}

void GltfSeeds(const std::string& out) {
  // Two instances of two classes, a textured metallic and a plain material:
  // every part of the importer (extras, materials, embedded PNGs) is reached.
  const std::string glb = ScratchDir() + "/two_boxes.glb";
  sim::ExportGlb(testing::MakeTwoBoxScene(), glb);
  sim::Scene scene;
  sim::ImportGltf(Seed(out, "gltf", "two_boxes.glb", Written(glb)), {}, &scene);
  Expect(scene.meshes.size() == 2, "two_boxes.glb reads back as two meshes");
}

void VocabularySeeds(const std::string& out) {
  // Version 2 from the trainer: 3 x 2, three images of random descriptors.
  cv::RNG rng(7);
  std::vector<cv::Mat> images;
  for (int i = 0; i < 3; ++i) {
    cv::Mat d(20, slam::kDescriptorBytes, CV_8U);
    rng.fill(d, cv::RNG::UNIFORM, 0, 256);
    images.push_back(d);
  }
  slam::Vocabulary::Options options;
  options.branching = 3;
  options.depth = 2;
  const std::string trained = ScratchDir() + "/trained.bin";
  slam::Vocabulary::Train(images, options).Save(trained);
  Expect(
      !slam::Vocabulary::Load(Seed(out, "vocabulary", "trained_v2.bin", Written(trained)))
           .empty(),
      "trained_v2.bin loads");

  // Version 1, which Save no longer writes (slam/bow/vocabulary.cc has the
  // layout): a root with two words, all-zero and all-one descriptors.
  std::string v1 = "PTIVOCAB";
  auto u32 = [&v1](uint32_t v) {
    for (int i = 0; i < 4; ++i) v1.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  };
  // version, branching, depth, node_count, word_count, training_images
  for (const uint32_t v : {1u, 2u, 1u, 3u, 2u, 1u}) u32(v);
  for (const unsigned char fill : {0x00, 0xff}) {
    u32(0);  // parent: the root
    v1.append(slam::kDescriptorBytes, static_cast<char>(fill));
    const float weight = 0.5f;
    uint32_t bits = 0;
    std::memcpy(&bits, &weight, sizeof(bits));
    u32(bits);
  }
  const uint64_t h = Fnv1a64(v1);
  u32(static_cast<uint32_t>(h));
  u32(static_cast<uint32_t>(h >> 32));
  Expect(slam::Vocabulary::Load(Seed(out, "vocabulary", "two_words_v1.bin", v1))
                 .WordCount() == 2,
         "two_words_v1.bin loads with two words");
}

void TrajectorySeeds(const std::string& out) {
  std::vector<slam::StampedPose> poses(3);
  for (size_t i = 0; i < poses.size(); ++i) {
    poses[i].t_ns = 1700000000000000000LL + static_cast<int64_t>(i) * 50000000;
    poses[i].world_from_cam.translation = Eigen::Vector3d(0.1 * i, -2.0, 1.5);
  }
  const std::string path = ScratchDir() + "/poses.txt";
  slam::WriteTumTrajectory(path, poses);
  Expect(slam::ReadTumTrajectory(
             Seed(out, "tum_trajectory", "three_poses.txt", Written(path)))
                 .size() == 3,
         "three_poses.txt reads back three poses");
}

void GnssSeeds(const std::string& out) {
  std::vector<slam::GnssFix> fixes(3);
  for (size_t i = 0; i < fixes.size(); ++i) {
    fixes[i].t_ns = static_cast<int64_t>(i) * 200000000;
    fixes[i].wgs84 = {30.4921 + 1e-6 * i, 114.4102, 37.5};
    fixes[i].enu_m = Eigen::Vector3d(0.1 * i, -7.0, 13.65);
    fixes[i].accuracy_horizontal_m = 3.0;
    fixes[i].accuracy_vertical_m = 5.0;
  }
  Expect(slam::ReadGnssCsv(Seed(out, "gnss", "three_fixes.csv", slam::GnssCsv(fixes)))
                 .size() == 3,
         "three_fixes.csv reads back three fixes");
}

// One sequence seed: the files of kSequenceFiles, opened as the target does.
void SequenceSeed(const std::string& out, const std::string& name,
                  const std::vector<std::string>& files) {
  const std::string packed = JoinFiles(files);
  Seed(out, "sequence", name, packed);
  const std::string dir = ScratchDir() + "/sequence";
  WriteFileSet(dir, kSequenceFiles, packed);
  const std::string fallback =
      files[4].empty() ? "" : dir + "/" + kSequenceFallbackCamera;
  Expect(slam::OpenSequence(dir, fallback).frames.size() == 2,
         name + " opens with two frames");
}

void SequenceSeeds(const std::string& out) {
  const slam::Camera camera = slam::Camera::FromFov(64, 48, 90.0);
  const std::string orb = ScratchDir() + "/camera.yaml";
  const std::string euroc = ScratchDir() + "/sensor.yaml";
  slam::WriteOrbSlamCameraYaml(orb, camera, 20.0, {1500, 1.2, 8, 20, 7});
  slam::WriteEurocSensorYaml(euroc, camera, 20.0);
  const std::string rgb =
      "# timestamp filename\n1.000000000 rgb/1.000000000.png\n"
      "1.050000000 rgb/1.050000000.png\n";
  const std::string csv =
      "#timestamp [ns],filename\n1000000000,1000000000.png\n1050000000,1050000000.png\n";
  const std::string segmentation =
      "# segmentation\n# written by PTI-Sim\n# timestamp filename\n"
      "1.050000000 segmentation/000001.050000.png\n";
  // In kSequenceFiles order: rgb.txt, data.csv, camera.yaml, sensor.yaml,
  // the fallback camera, segmentation.txt.
  SequenceSeed(out, "tum", {rgb, "", Written(orb), "", "", ""});
  SequenceSeed(out, "euroc", {"", csv, "", Written(euroc), "", ""});
  SequenceSeed(out, "tum_fallback_camera", {rgb, "", "", "", Written(orb), ""});
  SequenceSeed(out, "tum_segmentation", {rgb, "", Written(orb), "", "", segmentation});
}

// A run's report.json with the fields the merge reads.
std::string Report(uint64_t seed, const std::string& set, double ate_m) {
  nlohmann::json r;
  r["configuration"] = {{"seed", seed},
                        {"plan", "flightplans/circumvolant.yaml"},
                        {"lighting", "scenes/lighting/normal.yaml"},
                        {"set", nlohmann::json::array({set})}};
  r["tracking"] = {{"frames", 1200}, {"tracked_frames", 1190}};
  r["success"] = {{"success", true}};
  r["ate"] = {{"sim3", {{"rmse_m", ate_m}}}};
  r["objects"] = {{"truth_visible", 3},   {"mapped_visible", 3},
                  {"duplicates", 0},      {"ghosts", 0},
                  {"rmse_m", 0.05},       {"points_per_batch", {{"median_points", 120}}},
                  {"batch_period_s", 1.2}};
  r["geo"] = {{"association_correct", true}, {"rmse_m", 0.3}, {"max_m", 0.5}};
  r["timing"] = {{"semantic_batch_ms", {{"median", 150.0}}},
                 {"depth_ms", {{"median", 40.0}}},
                 {"positioning_ms", {{"median", 2.0}}}};
  return r.dump(2);
}

// One sweep_results seed: the files of kSweepFiles, merged as the target does.
void SweepSeed(const std::string& out, const std::string& name,
               const std::vector<std::string>& files, size_t results) {
  const std::string packed = JoinFiles(files);
  Seed(out, "sweep_results", name, packed);
  const std::string dir = ScratchDir() + "/sweep";
  WriteFileSet(dir, kSweepFiles, packed);
  Expect(tools::ReadResults({dir}).results.size() == results,
         name + " merges " + std::to_string(results) + " results");
}

// A manifest as `ptisim sweep` writes it for `axis` and seed 1.
std::string Manifest(const tools::SweepAxis& axis, const std::string& kind) {
  const std::vector<tools::SweepJob> jobs = tools::ExpandSweep({axis}, {1}, {});
  std::vector<std::string> commands;
  for (const tools::SweepJob& job : jobs)
    commands.push_back(tools::JobCommand("ptisim", job, "/sweep"));
  return tools::SweepManifest(jobs, commands, kind).dump(2);
}

void SweepSeeds(const std::string& out) {
  // In kSweepFiles order: sweep.json, the reports of job_0001 and job_0002,
  // a run folder's report.json.
  SweepSeed(out, "sweep",
            {Manifest(tools::SetAxis("slam.semantic.window=6,8"), "sweep"),
             Report(1, "slam.semantic.window=6", 0.2),
             Report(1, "slam.semantic.window=8", 0.25), ""},
            2);
  // job_0002 has not run: a problem, the rest merged.
  SweepSeed(out, "stress_one_missing",
            {Manifest(tools::ScenarioAxis("normal,flashes"), "stress"),
             Report(1, "", 0.3), "", ""},
            1);
  SweepSeed(out, "run_folder", {"", "", "", Report(2, "slam.orb.features=1500", 0.4)}, 1);
}

}  // namespace
}  // namespace ptisim::fuzz

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT\n", argv[0]);
    return 2;
  }
  using namespace ptisim::fuzz;
  try {
    GltfSeeds(argv[1]);
    VocabularySeeds(argv[1]);
    TrajectorySeeds(argv[1]);
    GnssSeeds(argv[1]);
    SequenceSeeds(argv[1]);
    SweepSeeds(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
