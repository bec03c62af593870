#pragma once
// Visual vocabulary of binary (ORB) descriptors: a tree built by hierarchical
// k-majority clustering whose leaves are the words, each with an inverse
// document frequency weight. It turns an image's descriptors into a tf-idf
// bag-of-words vector for place recognition and into a feature vector that
// groups features by tree node to speed up descriptor matching. This is the
// role DBoW2 plays in ORB-SLAM (Galvez-Lopez and Tardos, T-RO 2012; Mur-Artal
// et al., T-RO 2015, Section III-C), written from scratch.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "slam/bow/bow_vector.h"

namespace ptisim::slam {

// A 256-bit binary descriptor as four 64-bit words holding the 32 bytes of a
// descriptor row in memory order (so converting back gives the same bytes).
using BinaryDescriptor = std::array<uint64_t, 4>;

// Bytes of one descriptor row (rBRIEF: 256 bits).
constexpr int kDescriptorBytes = 32;

// The 32 bytes at `bytes` as a BinaryDescriptor.
BinaryDescriptor ToBinaryDescriptor(const uint8_t* bytes);

// Number of differing bits, 0 .. 256.
int HammingDistance(const BinaryDescriptor& a, const BinaryDescriptor& b);

// Nodes are numbered breadth-first: 0 is the root, then come its children in
// order, then theirs, level by level; words are the leaves in node order.
// Train and Load both number this way, so a vocabulary and its saved and
// reloaded copy give the same word and node ids.
class Vocabulary {
 public:
  // Children per node at most: a child count is one byte in the file.
  static constexpr int kMaxBranching = 255;

  struct Options {
    int branching = 10;       // children per node, k (as DBoW2's ORB vocabulary)
    int depth = 5;            // levels below the root, L: at most k^L words
                              // (10^5: recalls places better than 10^4 on
                              // held-out renders, file 3.85 MiB; see
                              // assets/vocabulary/README.md)
    int max_iterations = 10;  // k-majority iterations per node (stops earlier
                              // when the assignment is stable)
    uint64_t seed = 1;        // seeds the k-means++ draws of every node
    // 2 <= branching <= kMaxBranching, depth >= 1, branching^depth <= 2^24,
    // max_iterations >= 1.
    bool Check() const;
  };

  // Levels up from the leaves for FeatureVector nodes by default: level 2 of
  // a depth-5 tree (at most 100 nodes), the level ORB-SLAM uses (depth 6, 4 up).
  static constexpr int kDefaultLevelsUp = 3;

  // An empty vocabulary (no words); Train or Load make usable ones.
  Vocabulary() = default;

  // Builds the tree from the descriptors of a set of training images (each
  // CV_8U with 32 columns; empty matrices allowed) and weights every word by
  // idf = log(N / n), N the images with descriptors, n those containing the
  // word. Deterministic for a seed. Throws InputError when there is not a
  // single descriptor.
  static Vocabulary Train(const std::vector<cv::Mat>& descriptors_per_image,
                          const Options& options);

  // Bag of words of an image's descriptors (CV_8U, 32 columns, one row per
  // feature): tf-idf weights, L1-normalised, words of zero idf left out; and
  // its feature vector: for every feature, the node `levels_up` levels above
  // the leaves on its path (the leaf itself when the path is shorter). Either
  // output may be null.
  void Transform(const cv::Mat& descriptors, BowVector* bow, FeatureVector* features,
                 int levels_up = kDefaultLevelsUp) const;

  // Word of one descriptor: the leaf reached by descending to the nearest
  // child (Hamming distance, ties to the first child) from the root.
  WordId WordOf(const BinaryDescriptor& descriptor) const;

  // Idf weight of a word.
  double WordWeight(WordId word) const;

  // L1 similarity of two bags of words in [0, 1] (see L1Score).
  static double Score(const BowVector& a, const BowVector& b) { return L1Score(a, b); }

  // Writes the compact binary file (format version 2, described in
  // vocabulary.cc), atomically: a temporary file in the same folder is
  // renamed over `path`. Throws InputError naming the path when writing fails.
  void Save(const std::string& path) const;

  // The vocabulary in DBoW2's text format, which ORB-SLAM2/3 load with
  // TemplatedVocabulary::loadFromTextFile: a line "k L  scoring weighting"
  // (0 0: DBoW2's L1_NORM scoring and TF_IDF weighting, ORB-SLAM's), then one
  // line per node but the root, in node order (parents before children):
  // "parent is_leaf d0 ... d31 weight", the descriptor's 32 bytes in decimal.
  // DBoW2 numbers nodes and words in file order, so its ids are ours.
  std::string Dbow2Text() const;

  // Reads a file written by Save (version 2) or by the older Save (version 1,
  // renumbered breadth-first). Throws InputError naming the file and the
  // field on a missing file, bad magic or version, truncation, out-of-range
  // values, a malformed tree, trailing bytes or a checksum mismatch.
  static Vocabulary Load(const std::string& path);

  // Number of words (leaves).
  int WordCount() const { return static_cast<int>(word_nodes_.size()); }
  // Number of tree nodes including the root.
  int NodeCount() const { return static_cast<int>(nodes_.size()); }
  // Children per node at most (k).
  int branching() const { return branching_; }
  // Levels below the root at most (L).
  int depth() const { return depth_; }
  // Images the idf weights were computed from.
  int training_images() const { return training_images_; }
  // True before Train or Load.
  bool empty() const { return word_nodes_.empty(); }

 private:
  struct Node {
    BinaryDescriptor descriptor{};  // cluster centre (unused for the root)
    float weight = 0.0f;            // idf for a leaf, 0 for inner nodes
    NodeId parent = 0;              // parent node (the root is its own parent)
    NodeId first_child = 0;         // children are contiguous
    int num_children = 0;           // 0 for a leaf
    int level = 0;                  // 0 for the root
    WordId word = 0;                // word id of a leaf
  };

  // Derives children, levels and word ids from the parent of every node and
  // checks the tree; `source` names the file in InputError.
  void LinkNodes(const std::string& source);
  // Renumbers the linked nodes breadth-first (siblings keep their order, so
  // every descriptor reaches the same leaf) and relinks them.
  void RenumberBreadthFirst();
  // Leaf reached from the root by `descriptor`; `node_at_level` (if not null)
  // receives the node at `level` on the path, or the leaf when shallower.
  NodeId Descend(const BinaryDescriptor& descriptor, int level,
                 NodeId* node_at_level) const;

  int branching_ = 0;
  int depth_ = 0;
  int training_images_ = 0;
  std::vector<Node> nodes_;
  std::vector<NodeId> word_nodes_;  // node of every word
};

}  // namespace ptisim::slam
