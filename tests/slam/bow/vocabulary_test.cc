#include "slam/bow/vocabulary.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "slam/core/error.h"
#include "slam/core/random.h"
#include "tests/slam/bow/synthetic_descriptors.h"
#include "tests/testing/expect_input_error.h"

namespace ptisim::slam {
namespace {

namespace fs = std::filesystem;
using ptisim::testing::ExpectInputError;
using testing::ClusterMembers;
using testing::NoisyCopy;
using testing::RandomDescriptors;
using testing::Row;

// Training images drawn from `num_clusters` random centres: image i holds
// `per_image` members (3 flipped bits) of each of a few clusters.
struct ClusteredSet {
  cv::Mat centres;
  std::vector<cv::Mat> images;
};

ClusteredSet MakeClusteredSet(int num_clusters, int num_images, int clusters_per_image,
                              int per_cluster, uint64_t seed) {
  Rng rng(seed);
  ClusteredSet set;
  set.centres = RandomDescriptors(num_clusters, &rng);
  for (int i = 0; i < num_images; ++i) {
    cv::Mat image;
    for (int c = 0; c < clusters_per_image; ++c) {
      const int centre = static_cast<int>(rng.UniformInt(0, num_clusters - 1));
      image.push_back(ClusterMembers(set.centres, centre, per_cluster, 3, &rng));
    }
    set.images.push_back(image);
  }
  return set;
}

Vocabulary::Options SmallOptions(int branching, int depth, uint64_t seed = 1) {
  Vocabulary::Options o;
  o.branching = branching;
  o.depth = depth;
  o.seed = seed;
  return o;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void PutU32At(std::string* bytes, size_t offset, uint32_t v) {
  for (int i = 0; i < 4; ++i)
    (*bytes)[offset + i] = static_cast<char>((v >> (8 * i)) & 0xff);
}

// A fresh folder per test, removed afterwards.
class VocabularyFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("ptisim_vocabulary_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST(Vocabulary, HammingDistanceCountsDifferingBits) {
  Rng rng(3);
  const cv::Mat a = RandomDescriptors(1, &rng);
  EXPECT_EQ(HammingDistance(Row(a, 0), Row(a, 0)), 0);
  EXPECT_EQ(HammingDistance(Row(a, 0), Row(testing::FlipBits(a, 17, &rng), 0)), 17);
  cv::Mat inverted;
  cv::bitwise_not(a, inverted);
  EXPECT_EQ(HammingDistance(Row(a, 0), Row(inverted, 0)), 256);
  const cv::Mat b = RandomDescriptors(1, &rng);
  EXPECT_EQ(HammingDistance(Row(a, 0), Row(b, 0)), cv::norm(a, b, cv::NORM_HAMMING));
}

TEST(Vocabulary, OptionsCheck) {
  EXPECT_TRUE(Vocabulary::Options{}.Check());
  EXPECT_FALSE(SmallOptions(1, 3).Check());
  EXPECT_FALSE(SmallOptions(10, 0).Check());
  EXPECT_FALSE(SmallOptions(10, 8).Check());  // 10^8 words
  Vocabulary::Options o;
  o.max_iterations = 0;
  EXPECT_FALSE(o.Check());
}

TEST(Vocabulary, ClusterMembersShareOneWord) {
  // 8 well separated centres (~128 bits apart), members 3 bits off: a
  // one-level tree with 8 branches must give one word per cluster, whatever
  // the seed.
  const int kClusters = 8;
  Rng rng(11);
  const cv::Mat centres = RandomDescriptors(kClusters, &rng);
  std::vector<cv::Mat> members(kClusters);
  for (int c = 0; c < kClusters; ++c)
    members[c] = ClusterMembers(centres, c, 40, 3, &rng);
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const Vocabulary v = Vocabulary::Train(members, SmallOptions(kClusters, 1, seed));
    ASSERT_EQ(v.WordCount(), kClusters);
    std::set<WordId> words;
    for (int c = 0; c < kClusters; ++c) {
      const WordId w = v.WordOf(Row(members[c], 0));
      words.insert(w);
      for (int m = 0; m < members[c].rows; ++m) {
        EXPECT_EQ(v.WordOf(Row(members[c], m)), w) << "seed " << seed << " cluster " << c;
      }
      // A fresh noisy member of the same cluster lands there too.
      EXPECT_EQ(v.WordOf(Row(ClusterMembers(centres, c, 1, 5, &rng), 0)), w);
    }
    EXPECT_EQ(words.size(), size_t{kClusters}) << "seed " << seed;
  }
}

TEST(Vocabulary, TwoLevelTreeSeparatesSubClusters) {
  // 4 groups of 4 sub-clusters: sub-centres 16 bits from their group centre,
  // groups ~128 bits apart. A 4 x 2 tree must give each sub-cluster one word
  // of its own.
  Rng rng(5);
  const cv::Mat groups = RandomDescriptors(4, &rng);
  std::vector<cv::Mat> images;
  std::vector<cv::Mat> sub_centres;
  for (int g = 0; g < 4; ++g) {
    for (int s = 0; s < 4; ++s) {
      sub_centres.push_back(testing::FlipBits(groups.row(g), 16, &rng));
      images.push_back(ClusterMembers(sub_centres.back(), 0, 30, 2, &rng));
    }
  }
  const Vocabulary v = Vocabulary::Train(images, SmallOptions(4, 2, 7));
  EXPECT_EQ(v.WordCount(), 16);
  std::set<WordId> words;
  for (const cv::Mat& image : images) {
    const WordId w = v.WordOf(Row(image, 0));
    words.insert(w);
    for (int m = 0; m < image.rows; ++m) EXPECT_EQ(v.WordOf(Row(image, m)), w);
  }
  EXPECT_EQ(words.size(), 16u);
}

TEST(Vocabulary, IdfIsLogOfImageRatio) {
  // Cluster 0 is in all 7 images (idf log(7/7) = 0), cluster i + 1 only in
  // image i (idf log 7).
  const int kImages = 7;
  Rng rng(2);
  const cv::Mat centres = RandomDescriptors(kImages + 1, &rng);
  std::vector<cv::Mat> images;
  for (int i = 0; i < kImages; ++i) {
    cv::Mat image = ClusterMembers(centres, 0, 10, 3, &rng);
    image.push_back(ClusterMembers(centres, i + 1, 10, 3, &rng));
    images.push_back(image);
  }
  images.push_back(cv::Mat());  // an image without features does not count
  const Vocabulary v = Vocabulary::Train(images, SmallOptions(kImages + 1, 1));
  EXPECT_EQ(v.training_images(), kImages);
  EXPECT_NEAR(v.WordWeight(v.WordOf(Row(centres, 0))), 0.0, 1e-7);
  for (int c = 1; c <= kImages; ++c) {
    EXPECT_NEAR(v.WordWeight(v.WordOf(Row(centres, c))), std::log(7.0), 1e-6);
  }

  // Term frequency: 3 features of cluster 1, 1 of cluster 2, 5 of cluster 0
  // (idf 0, left out) give weights 3/4 and 1/4.
  cv::Mat query = ClusterMembers(centres, 1, 3, 2, &rng);
  query.push_back(ClusterMembers(centres, 2, 1, 2, &rng));
  query.push_back(ClusterMembers(centres, 0, 5, 2, &rng));
  BowVector bow;
  v.Transform(query, &bow, nullptr);
  ASSERT_EQ(bow.size(), 2u);
  EXPECT_TRUE(IsSortedBowVector(bow));
  EXPECT_NEAR(L1Norm(bow), 1.0, 1e-12);
  for (const BowEntry& e : bow) {
    const double expected = e.word == v.WordOf(Row(centres, 1)) ? 0.75 : 0.25;
    EXPECT_NEAR(e.weight, expected, 1e-7);
  }
}

TEST(Vocabulary, FeatureVectorGroupsFeaturesByNode) {
  const ClusteredSet set = MakeClusteredSet(200, 40, 10, 5, 4);
  const Vocabulary v = Vocabulary::Train(set.images, SmallOptions(5, 3));
  const cv::Mat& image = set.images[3];
  // Leaves (0 levels up): features with the same word share a node.
  FeatureVector leaves;
  v.Transform(image, nullptr, &leaves, 0);
  int total = 0;
  for (size_t i = 0; i < leaves.size(); ++i) {
    if (i > 0) {
      EXPECT_LT(leaves[i - 1].node, leaves[i].node);
    }
    const WordId w = v.WordOf(Row(image, leaves[i].feature_indices[0]));
    for (int f : leaves[i].feature_indices) EXPECT_EQ(v.WordOf(Row(image, f)), w);
    total += static_cast<int>(leaves[i].feature_indices.size());
  }
  EXPECT_EQ(total, image.rows);
  // Two levels up: at most 5 nodes (level 1); every feature once, ascending.
  FeatureVector coarse;
  v.Transform(image, nullptr, &coarse, 2);
  EXPECT_LE(coarse.size(), 5u);
  std::vector<int> seen;
  for (const FeatureNode& n : coarse) {
    for (size_t i = 1; i < n.feature_indices.size(); ++i) {
      EXPECT_LT(n.feature_indices[i - 1], n.feature_indices[i]);
    }
    seen.insert(seen.end(), n.feature_indices.begin(), n.feature_indices.end());
  }
  EXPECT_EQ(static_cast<int>(seen.size()), image.rows);
  // As many levels up as the depth: everything under the root.
  FeatureVector root;
  v.Transform(image, nullptr, &root, 3);
  ASSERT_EQ(root.size(), 1u);
  EXPECT_EQ(root[0].node, 0u);
  EXPECT_EQ(static_cast<int>(root[0].feature_indices.size()), image.rows);
}

TEST(Vocabulary, ScoreIsOneForSelfAndZeroForDisjoint) {
  const BowVector a = MakeBowVector({{1, 2.0}, {5, 1.0}, {9, 1.0}});
  const BowVector b = MakeBowVector({{2, 1.0}, {6, 3.0}});
  EXPECT_DOUBLE_EQ(Vocabulary::Score(a, a), 1.0);
  EXPECT_DOUBLE_EQ(Vocabulary::Score(a, b), 0.0);
  EXPECT_DOUBLE_EQ(Vocabulary::Score(a, BowVector{}), 0.0);
  // Closed form: a = (0.5, 0.25, 0.25) on words 1, 5, 9; c = 0.5 on 1 and 5.
  const BowVector c = MakeBowVector({{5, 1.0}, {1, 1.0}});
  EXPECT_NEAR(Vocabulary::Score(a, c), 1.0 - 0.5 * (0.0 + 0.25 + 0.25), 1e-12);
  EXPECT_NEAR(Vocabulary::Score(a, c), Vocabulary::Score(c, a), 1e-15);
}

TEST(Vocabulary, NoisyCopyScoresHighAndUnrelatedLow) {
  const ClusteredSet set = MakeClusteredSet(1000, 100, 20, 5, 9);
  const Vocabulary v = Vocabulary::Train(set.images, SmallOptions(10, 3));
  Rng rng(21);
  const cv::Mat& image = set.images[0];
  BowVector bow, noisy, other, random;
  v.Transform(image, &bow, nullptr);
  v.Transform(NoisyCopy(image, 4, &rng), &noisy, nullptr);
  v.Transform(set.images[1], &other, nullptr);
  v.Transform(RandomDescriptors(image.rows, &rng), &random, nullptr);
  const double same = Vocabulary::Score(bow, noisy);
  EXPECT_GT(same, 0.7);
  EXPECT_LT(Vocabulary::Score(bow, other), 0.3);
  EXPECT_LT(Vocabulary::Score(bow, random), 0.3);
  EXPECT_GT(same, 2.0 * Vocabulary::Score(bow, other));
}

TEST(Vocabulary, TrainingIsDeterministicForASeed) {
  const ClusteredSet set = MakeClusteredSet(300, 30, 10, 5, 6);
  const Vocabulary a = Vocabulary::Train(set.images, SmallOptions(6, 3, 42));
  const Vocabulary b = Vocabulary::Train(set.images, SmallOptions(6, 3, 42));
  const Vocabulary c = Vocabulary::Train(set.images, SmallOptions(6, 3, 43));
  ASSERT_EQ(a.NodeCount(), b.NodeCount());
  BowVector ba, bb, bc;
  a.Transform(set.images[0], &ba, nullptr);
  b.Transform(set.images[0], &bb, nullptr);
  c.Transform(set.images[0], &bc, nullptr);
  ASSERT_EQ(ba.size(), bb.size());
  for (size_t i = 0; i < ba.size(); ++i) {
    EXPECT_EQ(ba[i].word, bb[i].word);
    EXPECT_EQ(ba[i].weight, bb[i].weight);
  }
  // Another seed draws other seeds: the word numbering changes.
  bool differs = ba.size() != bc.size();
  for (size_t i = 0; !differs && i < ba.size(); ++i) differs = ba[i].word != bc[i].word;
  EXPECT_TRUE(differs);
}

TEST(Vocabulary, TrainingWithoutDescriptorsThrows) {
  ExpectInputError(
      [] {
        Vocabulary::Train({cv::Mat(), cv::Mat()}, Vocabulary::Options{});
      },
      {"descriptors"});
}

TEST_F(VocabularyFiles, SaveLoadRoundTrip) {
  const ClusteredSet set = MakeClusteredSet(300, 30, 10, 5, 8);
  const Vocabulary v = Vocabulary::Train(set.images, SmallOptions(6, 3));
  v.Save(Path("v.bin"));
  EXPECT_FALSE(fs::exists(Path("v.bin") + ".tmp" + std::to_string(::getpid())));
  const Vocabulary w = Vocabulary::Load(Path("v.bin"));
  EXPECT_EQ(w.WordCount(), v.WordCount());
  EXPECT_EQ(w.NodeCount(), v.NodeCount());
  EXPECT_EQ(w.branching(), 6);
  EXPECT_EQ(w.depth(), 3);
  EXPECT_EQ(w.training_images(), 30);
  for (int word = 0; word < v.WordCount(); ++word) {
    EXPECT_EQ(w.WordWeight(word), v.WordWeight(word));
  }
  Rng rng(1);
  for (const cv::Mat& d :
       {set.images[2], NoisyCopy(set.images[5], 6, &rng), RandomDescriptors(100, &rng)}) {
    BowVector bv, bw;
    FeatureVector fv, fw;
    v.Transform(d, &bv, &fv);
    w.Transform(d, &bw, &fw);
    ASSERT_EQ(bv.size(), bw.size());
    for (size_t i = 0; i < bv.size(); ++i) {
      EXPECT_EQ(bv[i].word, bw[i].word);
      EXPECT_EQ(bv[i].weight, bw[i].weight);
    }
    ASSERT_EQ(fv.size(), fw.size());
    for (size_t i = 0; i < fv.size(); ++i) {
      EXPECT_EQ(fv[i].node, fw[i].node);
      EXPECT_EQ(fv[i].feature_indices, fw[i].feature_indices);
    }
  }
  // Saving the loaded vocabulary gives the same bytes.
  w.Save(Path("w.bin"));
  EXPECT_EQ(ReadBytes(Path("v.bin")), ReadBytes(Path("w.bin")));
}

TEST_F(VocabularyFiles, BadFilesThrowNamingFileAndField) {
  const ClusteredSet set = MakeClusteredSet(100, 10, 10, 5, 3);
  Vocabulary::Train(set.images, SmallOptions(4, 2)).Save(Path("good.bin"));
  const std::string good = ReadBytes(Path("good.bin"));
  const std::string bad = Path("bad.bin");
  auto expect = [&](const std::string& bytes, const std::string& field) {
    WriteBytes(bad, bytes);
    ExpectInputError([&] { Vocabulary::Load(bad); }, {bad, field});
  };
  ExpectInputError([&] { Vocabulary::Load(Path("missing.bin")); }, {"missing.bin"});

  std::string b = good;
  b[0] = 'X';
  expect(b, "magic");
  expect("PTIV", "magic");  // shorter than the magic
  b = good;
  PutU32At(&b, 8, 2);
  expect(b, "version");
  b = good;
  PutU32At(&b, 12, 1);
  expect(b, "branching");
  b = good;
  PutU32At(&b, 16, 0);
  expect(b, "depth");
  b = good;
  PutU32At(&b, 20, 1000000);  // more nodes than a 4 x 2 tree has
  expect(b, "node_count");
  b = good;
  PutU32At(&b, 24, 0);
  expect(b, "word_count");
  b = good;
  PutU32At(&b, 24, 3);  // in range but not the tree's leaf count
  expect(b, "word_count");
  // Truncation anywhere: in the header, in the nodes, in the checksum.
  for (const size_t size : {size_t{10}, size_t{30}, good.size() / 2, good.size() - 3}) {
    expect(good.substr(0, size), "truncated");
  }
  expect(good + "x", "checksum");  // trailing bytes
  // Node 1's parent pointing forward.
  b = good;
  PutU32At(&b, 32, 5);
  expect(b, "nodes[1].parent");
  // Node 1's weight NaN.
  b = good;
  PutU32At(&b, 32 + 36, 0x7fc00000u);
  expect(b, "nodes[1].weight");
  // A flipped bit in a descriptor: only the checksum sees it.
  b = good;
  b[32 + 4 + 7] ^= 0x10;
  expect(b, "checksum");
}

TEST(Vocabulary, ShippedAssetLoadsFast) {
  const std::string path = "assets/vocabulary/orb_vocabulary.bin";
  ASSERT_TRUE(fs::exists(path)) << "run the tests from the repository root";
  EXPECT_LE(fs::file_size(path), 5u * 1024 * 1024);
  const auto start = std::chrono::steady_clock::now();
  const Vocabulary v = Vocabulary::Load(path);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 1.0);
  EXPECT_EQ(v.branching(), 10);
  EXPECT_EQ(v.depth(), 5);
  EXPECT_GT(v.WordCount(), 10000);
  EXPECT_GT(v.training_images(), 100);
  // idf = log(N / n) lies in [0, log N].
  for (int word = 0; word < v.WordCount(); ++word) {
    ASSERT_GE(v.WordWeight(word), 0.0);
    ASSERT_LE(v.WordWeight(word), std::log(v.training_images()) + 1e-5);
  }
}

}  // namespace
}  // namespace ptisim::slam
