#include "slam/bow/vocabulary.h"

#include <unistd.h>

#include <array>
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

void PutU32(std::string* bytes, uint32_t v) {
  bytes->append(4, '\0');
  PutU32At(bytes, bytes->size() - 4, v);
}

void PutF32(std::string* bytes, float f) {
  uint32_t v = 0;
  std::memcpy(&v, &f, sizeof(v));
  PutU32(bytes, v);
}

// Appends the FNV-1a hash (64 bits) of `bytes`, as the file format ends.
void AppendChecksum(std::string* bytes) {
  uint64_t h = 14695981039346656037ULL;
  for (const char c : *bytes) {
    h ^= static_cast<uint8_t>(c);
    h *= 1099511628211ULL;
  }
  PutU32(bytes, static_cast<uint32_t>(h));
  PutU32(bytes, static_cast<uint32_t>(h >> 32));
}

// A hand-made vocabulary, k 2, L 3, in the trainer's order (node: parent):
//   0 root, 1 A: 0, 2 B: 0, 3 A1: 1, 4 A2: 1, 5 a: 3, 6 b: 3, 7 B1: 2, 8 B2: 2.
// Breadth-first it is root, A, B, A1, A2, B1, B2, a, b: the words (leaves)
// are A2 0, B1 1, B2 2, a 3, b 4. A = 0 bits, B = 256 bits; A1, A2 (B1, B2)
// flip bits 0-15, 16-31 of A (B); a, b add bit 100, 101 to A1. Each leaf's
// descriptor descends to itself.
struct TinyNode {
  uint32_t parent;
  std::array<uint8_t, kDescriptorBytes> descriptor;
  float weight;  // idf of a leaf
};

std::vector<TinyNode> TinyTree() {
  std::array<uint8_t, kDescriptorBytes> a{}, b{};
  b.fill(0xff);
  auto with = [](std::array<uint8_t, kDescriptorBytes> d, int byte, uint8_t v) {
    d[static_cast<size_t>(byte)] = v;
    return d;
  };
  const auto a1 = with(with(a, 0, 0xff), 1, 0xff);
  return {{0, {}, 0.0f},
          {0, a, 0.0f},
          {0, b, 0.0f},
          {1, a1, 0.0f},
          {1, with(with(a, 2, 0xff), 3, 0xff), 1.0f},
          {3, with(a1, 12, 0x10), 2.0f},
          {3, with(a1, 12, 0x20), 3.0f},
          {2, with(with(b, 0, 0), 1, 0), 4.0f},
          {2, with(with(b, 2, 0), 3, 0), 5.0f}};
}

// Trainer-order node of the breadth-first node i of the tiny tree.
constexpr uint32_t kTinyBreadthFirst[9] = {0, 1, 2, 3, 4, 7, 8, 5, 6};

std::string TinyHeader(uint32_t version) {
  std::string bytes = "PTIVOCAB";
  for (const uint32_t v : {version, 2u, 3u, 9u, 5u, 7u}) PutU32(&bytes, v);
  return bytes;
}

// The tiny tree as a version 1 file (trainer's order, 40 bytes per node).
std::string TinyV1File() {
  std::string bytes = TinyHeader(1);
  const std::vector<TinyNode> tree = TinyTree();
  for (size_t i = 1; i < tree.size(); ++i) {
    PutU32(&bytes, tree[i].parent);
    bytes.append(reinterpret_cast<const char*>(tree[i].descriptor.data()),
                 kDescriptorBytes);
    PutF32(&bytes, tree[i].weight);
  }
  AppendChecksum(&bytes);
  return bytes;
}

// The tiny tree as the version 2 file Save must write: child counts at
// offset 32, descriptors at 41, weights at 297, checksum at 317, 325 bytes.
std::string TinyV2File() {
  std::string bytes = TinyHeader(2);
  for (const int count : {2, 2, 2, 2, 0, 0, 0, 0, 0})
    bytes.push_back(static_cast<char>(count));
  const std::vector<TinyNode> tree = TinyTree();
  for (size_t i = 1; i < 9; ++i) {
    bytes.append(
        reinterpret_cast<const char*>(tree[kTinyBreadthFirst[i]].descriptor.data()),
        kDescriptorBytes);
  }
  for (const float w : {1.0f, 4.0f, 5.0f, 2.0f, 3.0f}) PutF32(&bytes, w);
  AppendChecksum(&bytes);
  return bytes;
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

// A vocabulary read back from DBoW2 text as TemplatedVocabulary::
// loadFromTextFile reads it: nodes numbered 1, 2, ... in line order, each
// naming an earlier parent; words numbered in the order of the leaf lines.
struct Dbow2Tree {
  int k = 0, levels = 0, scoring = -1, weighting = -1;
  std::vector<int> parent{0};
  std::vector<std::vector<int>> children{{}};
  std::vector<BinaryDescriptor> descriptor{{}};
  std::vector<double> weight{0.0};
  std::vector<int> word_of_node{-1};
  int words = 0;

  explicit Dbow2Tree(const std::string& text) {
    std::istringstream in(text);
    std::string line;
    std::getline(in, line);
    std::istringstream head(line);
    head >> k >> levels >> scoring >> weighting;
    while (std::getline(in, line)) {
      std::istringstream fields(line);
      const int id = static_cast<int>(parent.size());
      int p = -1, leaf = -1;
      fields >> p >> leaf;
      EXPECT_TRUE(p >= 0 && p < id) << "line of node " << id << ": parent " << p;
      uint8_t bytes[kDescriptorBytes];
      for (uint8_t& b : bytes) {
        int v = -1;
        fields >> v;
        EXPECT_TRUE(v >= 0 && v <= 255) << "node " << id;
        b = static_cast<uint8_t>(v);
      }
      double w = -1;
      fields >> w;
      EXPECT_TRUE(fields && (leaf == 0 || leaf == 1)) << "node " << id << ": " << line;
      std::string rest;
      EXPECT_FALSE(fields >> rest) << "node " << id << " has extra fields";
      parent.push_back(p);
      children.emplace_back();
      children[static_cast<size_t>(p)].push_back(id);
      descriptor.push_back(ToBinaryDescriptor(bytes));
      weight.push_back(w);
      word_of_node.push_back(leaf == 1 ? words++ : -1);
    }
  }

  // DBoW2's transform: the nearest child (ties to the first) down to a leaf.
  int WordOf(const BinaryDescriptor& d) const {
    int node = 0;
    while (!children[static_cast<size_t>(node)].empty()) {
      const std::vector<int>& c = children[static_cast<size_t>(node)];
      int best = c[0];
      for (const int child : c) {
        if (HammingDistance(d, descriptor[static_cast<size_t>(child)]) <
            HammingDistance(d, descriptor[static_cast<size_t>(best)])) {
          best = child;
        }
      }
      node = best;
    }
    return word_of_node[static_cast<size_t>(node)];
  }
};

TEST(Vocabulary, Dbow2TextReadsBackWithTheSameWordsAndWeights) {
  const ClusteredSet set = MakeClusteredSet(300, 30, 10, 5, 11);
  const Vocabulary v = Vocabulary::Train(set.images, SmallOptions(6, 3));
  const Dbow2Tree tree(v.Dbow2Text());
  EXPECT_EQ(tree.k, 6);
  EXPECT_EQ(tree.levels, 3);
  EXPECT_EQ(tree.scoring, 0);    // DBoW2's L1_NORM
  EXPECT_EQ(tree.weighting, 0);  // DBoW2's TF_IDF
  EXPECT_EQ(static_cast<int>(tree.parent.size()), v.NodeCount());
  ASSERT_EQ(tree.words, v.WordCount());
  // Every word's weight, and the word every training descriptor reaches.
  for (size_t node = 1; node < tree.parent.size(); ++node) {
    const int word = tree.word_of_node[node];
    if (word >= 0) {
      EXPECT_EQ(static_cast<float>(tree.weight[node]),
                static_cast<float>(v.WordWeight(static_cast<WordId>(word))))
          << "word " << word;
    } else {
      EXPECT_EQ(tree.weight[node], 0.0) << "inner node " << node;
    }
  }
  int checked = 0;
  for (const cv::Mat& image : set.images) {
    for (int r = 0; r < image.rows; ++r, ++checked) {
      const BinaryDescriptor d = Row(image, r);
      ASSERT_EQ(tree.WordOf(d), static_cast<int>(v.WordOf(d))) << "descriptor " << r;
    }
  }
  EXPECT_GT(checked, 1000);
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
  // Version 2 size: header, a child count per node, a descriptor per node
  // but the root, a weight per word, the checksum.
  const size_t nodes = static_cast<size_t>(v.NodeCount());
  EXPECT_EQ(fs::file_size(Path("v.bin")),
            32 + nodes + 32 * (nodes - 1) + 4 * static_cast<size_t>(v.WordCount()) + 8);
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

TEST(Vocabulary, TrainedNodesAreNumberedBreadthFirst) {
  // k 5, L 3: breadth-first, level-1 nodes are 1 .. 5 and level-2 nodes
  // 6 .. 30; the trainer's depth-first order puts level-2 nodes far beyond.
  const ClusteredSet set = MakeClusteredSet(300, 30, 10, 5, 12);
  const Vocabulary v = Vocabulary::Train(set.images, SmallOptions(5, 3));
  ASSERT_GT(v.NodeCount(), 31);
  FeatureVector level1, level2;
  cv::Mat all;
  for (const cv::Mat& image : set.images) all.push_back(image);
  v.Transform(all, nullptr, &level1, 2);
  v.Transform(all, nullptr, &level2, 1);
  EXPECT_EQ(level1.size(), 5u);
  for (const FeatureNode& n : level1) {
    EXPECT_GE(n.node, 1u);
    EXPECT_LE(n.node, 5u);
  }
  EXPECT_GT(level2.size(), 15u);
  for (const FeatureNode& n : level2) {
    EXPECT_GE(n.node, 6u);
    EXPECT_LE(n.node, 30u);
  }
}

TEST_F(VocabularyFiles, Version1LoadsRenumberedAndSavesAsVersion2) {
  WriteBytes(Path("v1.bin"), TinyV1File());
  const Vocabulary v = Vocabulary::Load(Path("v1.bin"));
  EXPECT_EQ(v.NodeCount(), 9);
  EXPECT_EQ(v.WordCount(), 5);
  EXPECT_EQ(v.branching(), 2);
  EXPECT_EQ(v.depth(), 3);
  EXPECT_EQ(v.training_images(), 7);
  // Trainer-order leaf -> breadth-first word; the weight follows the leaf.
  const std::vector<TinyNode> tree = TinyTree();
  const std::vector<std::pair<int, WordId>> leaf_words = {
      {4, 0}, {7, 1}, {8, 2}, {5, 3}, {6, 4}};
  for (const auto& [leaf, word] : leaf_words) {
    const BinaryDescriptor d = ToBinaryDescriptor(tree[leaf].descriptor.data());
    EXPECT_EQ(v.WordOf(d), word) << "leaf " << leaf;
    EXPECT_EQ(v.WordWeight(word), tree[leaf].weight) << "leaf " << leaf;
  }
  // Feature vector nodes are breadth-first ids: a (node 7) is under A1 (3)
  // and A (1); B1 (5, a level-2 leaf) is its own level-2 node, under B (2).
  cv::Mat query(2, kDescriptorBytes, CV_8U);
  std::memcpy(query.ptr(0), tree[5].descriptor.data(), kDescriptorBytes);
  std::memcpy(query.ptr(1), tree[7].descriptor.data(), kDescriptorBytes);
  FeatureVector up0, up1, up2;
  v.Transform(query, nullptr, &up0, 0);
  v.Transform(query, nullptr, &up1, 1);
  v.Transform(query, nullptr, &up2, 2);
  auto nodes = [](const FeatureVector& f) {
    std::vector<NodeId> ids;
    for (const FeatureNode& n : f) ids.push_back(n.node);
    return ids;
  };
  EXPECT_EQ(nodes(up0), (std::vector<NodeId>{5, 7}));
  EXPECT_EQ(nodes(up1), (std::vector<NodeId>{3, 5}));
  EXPECT_EQ(nodes(up2), (std::vector<NodeId>{1, 2}));
  // Saving writes exactly the documented version 2 layout, which loads back
  // to the same words.
  v.Save(Path("v2.bin"));
  EXPECT_EQ(ReadBytes(Path("v2.bin")), TinyV2File());
  const Vocabulary w = Vocabulary::Load(Path("v2.bin"));
  for (const auto& [leaf, word] : leaf_words) {
    EXPECT_EQ(w.WordOf(ToBinaryDescriptor(tree[leaf].descriptor.data())), word);
    EXPECT_EQ(w.WordWeight(word), tree[leaf].weight);
  }
}

TEST_F(VocabularyFiles, BadVersion2FilesThrowNamingFileAndField) {
  const std::string good = TinyV2File();
  ASSERT_EQ(good.size(), 325u);
  WriteBytes(Path("good.bin"), good);
  EXPECT_EQ(Vocabulary::Load(Path("good.bin")).WordCount(), 5);
  const std::string bad = Path("bad.bin");
  auto expect = [&](const std::string& bytes, const std::vector<std::string>& parts) {
    WriteBytes(bad, bytes);
    std::vector<std::string> all = parts;
    all.push_back(bad);
    ExpectInputError([&] { Vocabulary::Load(bad); }, all);
  };
  auto with_u32 = [&](size_t offset, uint32_t v) {
    std::string b = good;
    PutU32At(&b, offset, v);
    return b;
  };
  auto with_byte = [&](size_t offset, char v) {
    std::string b = good;
    b[offset] = v;
    return b;
  };
  ExpectInputError([&] { Vocabulary::Load(Path("missing.bin")); }, {"missing.bin"});
  expect(with_byte(0, 'X'), {"'magic'"});
  expect(with_u32(8, 3), {"'version'", "unsupported version 3"});
  expect(with_u32(8, 0), {"'version'"});
  expect(with_u32(12, 1), {"'branching'"});
  expect(with_u32(12, 256), {"'branching'"});
  expect(with_u32(16, 0), {"'depth'"});
  expect(with_u32(20, 1000000), {"'node_count'"});  // more than a 2 x 3 tree has
  expect(with_u32(24, 0), {"'word_count'"});
  expect(with_u32(24, 4), {"'word_count'", "5 leaves"});
  // Truncation in every section names the section.
  const std::vector<std::pair<size_t, std::string>> cuts = {
      {5, "'magic'"},         {10, "'version'"},      {30, "'training_images'"},
      {36, "'child_counts'"}, {100, "'descriptors'"}, {300, "'weights'"},
      {320, "'checksum'"}};
  for (const auto& [size, field] : cuts)
    expect(good.substr(0, size), {field, "truncated"});
  expect(good + "x", {"'checksum'", "1 unexpected bytes"});
  // Malformed child counts.
  expect(with_byte(32, 3), {"'child_counts[0]'", "more than branching 2"});
  expect(with_byte(32, 1), {"'child_counts'", "reach only 8 of node_count 9"});
  expect(with_byte(40, 1), {"'child_counts[8]'", "past node_count"});
  std::string deep = good;  // root 2, A 2, B 0, A1 2, A2 0, then a level-3 node with 2
  for (size_t i = 0; i < 9; ++i) deep[32 + i] = "\2\2\0\2\0\2\0\0\0"[i];
  expect(deep, {"'child_counts[5]'", "deeper than depth 3"});
  // Weights: not finite, negative.
  expect(with_u32(297 + 4, 0x7fc00000u), {"'weights[1]'"});
  expect(with_u32(297 + 16, 0xbf800000u), {"'weights[4]'"});  // -1.0f
  // A flipped bit in a descriptor or in the checksum: only the checksum sees it.
  expect(with_byte(41 + 7, static_cast<char>(good[41 + 7] ^ 0x10)),
         {"'checksum'", "mismatch"});
  expect(with_byte(320, static_cast<char>(good[320] ^ 0x01)), {"'checksum'", "mismatch"});
}

TEST_F(VocabularyFiles, BadVersion1FilesThrowNamingFileAndField) {
  const std::string good = TinyV1File();
  ASSERT_EQ(good.size(), 32u + 8 * 40 + 8);
  const std::string bad = Path("bad.bin");
  auto expect = [&](const std::string& bytes, const std::string& field) {
    WriteBytes(bad, bytes);
    ExpectInputError([&] { Vocabulary::Load(bad); }, {bad, field});
  };
  expect(good.substr(0, 100), "'nodes'");  // truncated
  std::string b = good;
  PutU32At(&b, 32, 5);  // node 1's parent after it
  expect(b, "'nodes[1].parent'");
  b = good;
  PutU32At(&b, 32 + 36, 0x7fc00000u);  // node 1's weight NaN
  expect(b, "'nodes[1].weight'");
  b = good;
  b[32 + 4 + 7] ^= 0x10;
  expect(b, "'checksum'");
}

TEST(Vocabulary, ShippedAssetLoadsFast) {
  const std::string path = "assets/vocabulary/orb_vocabulary.bin";
  ASSERT_TRUE(fs::exists(path)) << "run the tests from the repository root";
  // The repository tracks no file over 4 MiB; the asset is version 2.
  EXPECT_LT(fs::file_size(path), 4u * 1024 * 1024);
  const std::string bytes = ReadBytes(path);
  ASSERT_GE(bytes.size(), 12u);
  EXPECT_EQ(bytes.substr(8, 4), std::string("\2\0\0\0", 4));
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
