// ptisim vocab: train the visual vocabulary (bag of binary words) that the
// SLAM's place recognition loads, from images and the SLAM's own ORB
// extractor; and describe a vocabulary file.

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <tbb/parallel_for.h>
#include <opencv2/imgproc.hpp>

#include "slam/bow/vocabulary.h"
#include "slam/core/error.h"
#include "slam/core/image_io.h"
#include "slam/core/output_dir.h"
#include "slam/core/text_file.h"
#include "slam/frontend/orb_extractor.h"
#include "tools/ptisim/common.h"
#include "tools/ptisim/progress.h"
#include "tools/ptisim/slam_results.h"

namespace fs = std::filesystem;

namespace ptisim::tools {
namespace {

struct VocabTrainOptions {
  std::vector<std::string> inputs;  // image files or folders
  std::string out;
  int branching = slam::Vocabulary::Options{}.branching;
  int depth = slam::Vocabulary::Options{}.depth;
  int max_images = 0;  // 0: all
  int stride = 1;
  uint64_t seed = 1;
  bool force = false;
  bool quiet = false;
};

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

bool IsImageName(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

// Files as given, and *.png / *.jpg under folders (recursive, sorted per
// folder so the result does not depend on the file system's order).
std::vector<std::string> CollectImages(const std::vector<std::string>& inputs) {
  std::vector<std::string> images;
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (fs::is_regular_file(input, ec)) {
      images.push_back(input);
      continue;
    }
    if (!fs::is_directory(input, ec)) {
      throw slam::InputError(slam::InputLocation{input, 0, 0, ""},
                             "no such image file or folder");
    }
    std::vector<std::string> found;
    for (const auto& entry : fs::recursive_directory_iterator(input)) {
      if (entry.is_regular_file() && IsImageName(entry.path())) {
        found.push_back(entry.path().string());
      }
    }
    if (found.empty()) {
      throw slam::InputError(slam::InputLocation{input, 0, 0, ""},
                             "folder holds no *.png or *.jpg image");
    }
    std::sort(found.begin(), found.end());
    images.insert(images.end(), found.begin(), found.end());
  }
  return images;
}

// Every stride-th image, then at most max_images of them evenly spaced.
std::vector<std::string> Subsample(const std::vector<std::string>& all, int stride,
                                   int max_images) {
  std::vector<std::string> kept;
  for (size_t i = 0; i < all.size(); i += static_cast<size_t>(stride)) {
    kept.push_back(all[i]);
  }
  if (max_images > 0 && kept.size() > static_cast<size_t>(max_images)) {
    std::vector<std::string> even;
    for (size_t i = 0; i < static_cast<size_t>(max_images); ++i) {
      even.push_back(kept[i * kept.size() / static_cast<size_t>(max_images)]);
    }
    kept.swap(even);
  }
  return kept;
}

// An 8-bit image as grey (Rec.601 luma for colour); 16-bit depth maps and
// float images are refused rather than silently rescaled.
cv::Mat ReadGray8(const std::string& path) {
  const cv::Mat image = slam::ReadImage(path, slam::ReadMode::kAsIs);
  if (image.depth() != CV_8U) {
    throw slam::InputError(slam::InputLocation{path, 0, 0, ""},
                           "expected an 8-bit image (a depth map? pass the rgb/ folder "
                           "of a rendered sequence)");
  }
  if (image.channels() == 1) return image;
  cv::Mat gray;
  cv::cvtColor(image, gray, cv::COLOR_RGB2GRAY);
  return gray;
}

// ORB descriptors of every image, in the images' order; the first unreadable
// image (in that order) is reported.
std::vector<cv::Mat> ExtractDescriptors(const std::vector<std::string>& images,
                                        const Progress& progress) {
  const slam::OrbExtractor extractor{slam::OrbExtractor::Options{}};
  std::vector<cv::Mat> descriptors(images.size());
  std::vector<std::exception_ptr> errors(images.size());
  const size_t kChunk = 16;
  for (size_t begin = 0; begin < images.size(); begin += kChunk) {
    const size_t end = std::min(images.size(), begin + kChunk);
    tbb::parallel_for(begin, end, [&](size_t i) {
      try {
        descriptors[i] = extractor.Extract(ReadGray8(images[i])).descriptors;
      } catch (...) {
        errors[i] = std::current_exception();
      }
    });
    for (size_t i = begin; i < end; ++i) {
      if (errors[i]) std::rethrow_exception(errors[i]);
    }
    progress.Update(static_cast<long>(end));
  }
  progress.Finish();
  return descriptors;
}

void RunTrain(const VocabTrainOptions& o) {
  slam::Vocabulary::Options options;
  options.branching = o.branching;
  options.depth = o.depth;
  options.seed = o.seed;
  if (!options.Check()) {
    throw slam::InputError(slam::InputLocation{"--depth", 0, 0, ""},
                           "branching^depth must be at most 2^24 words");
  }
  // Inputs and output checked before the long part.
  slam::CheckWritableFile({o.out, o.force, o.inputs});
  std::error_code ec;
  const fs::path parent = fs::absolute(o.out).parent_path();
  if (!fs::is_directory(parent, ec)) {
    throw slam::InputError(slam::InputLocation{o.out, 0, 0, ""},
                           "folder " + parent.string() + " does not exist");
  }
  const std::vector<std::string> images =
      Subsample(CollectImages(o.inputs), o.stride, o.max_images);

  const Progress progress("vocab", "image", static_cast<long>(images.size()), o.quiet);
  const std::vector<cv::Mat> descriptors = ExtractDescriptors(images, progress);
  const double extract_s = progress.Seconds();
  size_t total = 0;
  for (const cv::Mat& d : descriptors) total += static_cast<size_t>(d.rows);
  if (total == 0) {
    throw slam::InputError(
        slam::InputLocation{o.inputs.front(), 0, 0, ""},
        "no ORB features in any of the " + std::to_string(images.size()) + " images");
  }
  if (progress.enabled()) {
    std::fprintf(stderr, "vocab: clustering %zu descriptors (branching %d, depth %d)\n",
                 total, o.branching, o.depth);
  }
  const auto train_start = std::chrono::steady_clock::now();
  const slam::Vocabulary vocabulary = slam::Vocabulary::Train(descriptors, options);
  const double train_s = SecondsSince(train_start);
  vocabulary.Save(o.out);
  std::printf(
      "wrote %s: %d words (branching %d, depth %d, %d nodes) from %zu images, %zu "
      "descriptors; features %.1f s, clustering %.1f s, %.2f MB\n",
      o.out.c_str(), vocabulary.WordCount(), vocabulary.branching(), vocabulary.depth(),
      vocabulary.NodeCount(), images.size(), total, extract_s, train_s,
      static_cast<double>(fs::file_size(o.out)) / (1024.0 * 1024.0));
}

void RunInfo(const std::string& path) {
  const auto start = std::chrono::steady_clock::now();
  const slam::Vocabulary vocabulary = slam::Vocabulary::Load(path);
  const double load_ms = 1e3 * SecondsSince(start);
  std::printf("%s\n", path.c_str());
  std::printf("  branching        %d\n", vocabulary.branching());
  std::printf("  depth            %d\n", vocabulary.depth());
  std::printf("  words            %d\n", vocabulary.WordCount());
  std::printf("  nodes            %d\n", vocabulary.NodeCount());
  std::printf("  training images  %d\n", vocabulary.training_images());
  std::printf("  file size        %.2f MB\n",
              static_cast<double>(fs::file_size(path)) / (1024.0 * 1024.0));
  std::printf("  load time        %.1f ms\n", load_ms);
}

struct VocabExportOptions {
  std::string vocabulary;  // "": the shipped one
  std::string format = "dbow2";
  std::string out;
  bool force = false;
};

void RunExport(const VocabExportOptions& o) {
  slam::CheckWritableFile({o.out, o.force, {o.vocabulary}});
  const std::shared_ptr<const slam::Vocabulary> vocabulary = LoadVocabulary(o.vocabulary);
  slam::WriteTextFile(o.out, vocabulary->Dbow2Text());
  std::printf(
      "wrote %s: %d words, %d nodes (branching %d, depth %d) in DBoW2's text format, "
      "%.1f MB; ORB-SLAM2/3 load it as their ORBvoc.txt\n",
      o.out.c_str(), vocabulary->WordCount(), vocabulary->NodeCount(),
      vocabulary->branching(), vocabulary->depth(),
      static_cast<double>(fs::file_size(o.out)) / (1024.0 * 1024.0));
}

}  // namespace

void AddVocabCommand(CLI::App* app) {
  CLI::App* vocab = app->add_subcommand(
      "vocab", "Train or describe the visual vocabulary (bag of binary words)");
  vocab->require_subcommand(1);

  auto o = std::make_shared<VocabTrainOptions>();
  CLI::App* train = vocab->add_subcommand(
      "train", "Train a vocabulary on the ORB features of images (files or folders)");
  train
      ->add_option("images", o->inputs,
                   "image files, or folders searched for *.png, *.jpg")
      ->required();
  train->add_option("--out", o->out, "vocabulary file to write")->required();
  train->add_option("--branching", o->branching, "children per tree node (k)")
      ->check(CLI::Range(2, 64))
      ->capture_default_str();
  train->add_option("--depth", o->depth, "tree levels below the root (L)")
      ->check(CLI::Range(1, 12))
      ->capture_default_str();
  train
      ->add_option("--max-images", o->max_images,
                   "use at most N images, evenly spaced (0: all)")
      ->check(CLI::NonNegativeNumber);
  train->add_option("--stride", o->stride, "keep every S-th image")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  train->add_option("--seed", o->seed, "seed of the k-means++ draws")
      ->check(kSeedCheck)
      ->capture_default_str();
  train->add_flag("--force", o->force, "replace an existing file");
  train->add_flag("--quiet", o->quiet, "no progress line");
  train->callback([o] { RunTrain(*o); });

  auto path = std::make_shared<std::string>();
  CLI::App* info = vocab->add_subcommand("info", "Describe a vocabulary file");
  info->add_option("file", *path, "vocabulary file")->required();
  info->callback([path] { RunInfo(*path); });

  auto e = std::make_shared<VocabExportOptions>();
  CLI::App* exp = vocab->add_subcommand(
      "export",
      "Write a vocabulary in another system's format (DBoW2 text: ORB-SLAM2/3)");
  exp->add_option("file", e->vocabulary, "vocabulary file (default: the shipped one)");
  exp->add_option("--format", e->format, "dbow2: ORB-SLAM2/3's ORBvoc.txt layout")
      ->check(CLI::IsMember({"dbow2"}))
      ->capture_default_str();
  exp->add_option("--out", e->out, "file to write")->required();
  exp->add_flag("--force", e->force, "replace an existing file");
  exp->callback([e] { RunExport(*e); });
}

}  // namespace ptisim::tools
