#pragma once
// Bag-of-words vectors of an image (word id -> tf-idf weight) and feature
// vectors (vocabulary node -> indices of the image's features under it), the
// two outputs of Vocabulary::Transform, as in DBoW2 (Galvez-Lopez and Tardos,
// "Bags of Binary Words for Fast Place Recognition in Image Sequences", T-RO
// 2012). Both are vectors sorted by id: merging two of them is a linear walk.

#include <cstdint>
#include <vector>

namespace ptisim::slam {

// Index of a leaf of the vocabulary tree, 0 .. WordCount() - 1.
using WordId = uint32_t;
// Index of any node of the vocabulary tree; 0 is the root.
using NodeId = uint32_t;

// One word of an image and its weight.
struct BowEntry {
  WordId word = 0;      // word id
  double weight = 0.0;  // tf-idf weight, > 0
};

// Words of an image sorted by increasing id, each at most once, weights L1
// normalised (they sum to 1) unless the vector is empty.
using BowVector = std::vector<BowEntry>;

// The features of an image under one vocabulary node.
struct FeatureNode {
  NodeId node = 0;                   // node id at the chosen level
  std::vector<int> feature_indices;  // rows of the descriptor matrix, increasing
};

// Nodes of an image sorted by increasing id, each at most once.
using FeatureVector = std::vector<FeatureNode>;

// Sorts `entries` by word, sums the weights of repeated words, drops
// non-positive weights and L1-normalises: the result is a valid BowVector.
BowVector MakeBowVector(std::vector<BowEntry> entries);

// True when `bow` is sorted by strictly increasing word with positive weights.
bool IsSortedBowVector(const BowVector& bow);

// Sum of the absolute weights.
double L1Norm(const BowVector& bow);

// L1 similarity of two L1-normalised vectors, 1 - 0.5 * |a - b|_1, in [0, 1]:
// 1 for equal vectors, 0 for vectors without a common word or when one is
// empty (DBoW2's L1 scoring, Nister and Stewenius 2006).
double L1Score(const BowVector& a, const BowVector& b);

// Number of words the two vectors have in common.
int SharedWordCount(const BowVector& a, const BowVector& b);

}  // namespace ptisim::slam
