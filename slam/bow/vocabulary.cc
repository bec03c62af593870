#include "slam/bow/vocabulary.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <utility>

#include "slam/core/check.h"
#include "slam/core/error.h"
#include "slam/core/hamming.h"
#include "slam/core/random.h"
#include "slam/core/text_file.h"

namespace ptisim::slam {
namespace {

// ---------------------------------------------------------------------------
// Hierarchical k-majority clustering (Nister and Stewenius, "Scalable
// Recognition with a Vocabulary Tree", CVPR 2006, for the tree; Grana et al.,
// "A fast approach for integrating ORB descriptors in the bag of words model",
// SPIE 2013, for the binary centre: the bitwise majority of the members
// minimises the summed Hamming distance to them). Seeding is greedy k-means++
// (Arthur and Vassilvitskii, SODA 2007, Section 5: several D^2 draws per
// centre, keeping the one that lowers the potential most), which makes a bad
// seed that splits one true cluster and merges two others much rarer.

struct TrainNode {
  NodeId parent = 0;
  BinaryDescriptor descriptor{};
};

class KMajorityTree {
 public:
  KMajorityTree(const std::vector<BinaryDescriptor>& data,
                const Vocabulary::Options& options)
      : data_(data), options_(options) {}

  // Builds the whole tree; node 0 is the root.
  std::vector<TrainNode> Build() {
    nodes_.assign(1, TrainNode{});
    std::vector<uint32_t> all(data_.size());
    for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<uint32_t>(i);
    Split(0, 0, std::move(all));
    return std::move(nodes_);
  }

 private:
  // Clusters the members of `node` into its children and recurses. A node
  // becomes a leaf at the maximum depth, with a single member, or when all its
  // members are equal.
  void Split(NodeId node, int level, std::vector<uint32_t> members) {
    if (level >= options_.depth || members.size() < 2) return;
    Rng rng(HashCombine(options_.seed, node));
    std::vector<BinaryDescriptor> centres = SeedCentres(members, &rng);
    if (centres.size() < 2) return;
    std::vector<int> assignment(members.size(), -1);
    Assign(members, centres, &assignment);
    for (int it = 0; it < options_.max_iterations; ++it) {
      UpdateCentres(members, assignment, &centres);
      if (!Assign(members, centres, &assignment)) break;  // stable: converged
    }
    // Children in centre order, dropping clusters left empty.
    std::vector<std::vector<uint32_t>> clusters(centres.size());
    for (size_t i = 0; i < members.size(); ++i) {
      clusters[static_cast<size_t>(assignment[i])].push_back(members[i]);
    }
    std::vector<uint32_t>().swap(members);
    std::vector<std::pair<NodeId, size_t>> children;
    for (size_t c = 0; c < clusters.size(); ++c) {
      if (clusters[c].empty()) continue;
      children.emplace_back(static_cast<NodeId>(nodes_.size()), c);
      nodes_.push_back(TrainNode{node, centres[c]});
    }
    for (const auto& [child, c] : children) {
      Split(child, level + 1, std::move(clusters[c]));
    }
  }

  // Greedy k-means++: the first centre uniformly, each next one the best of a
  // few draws with probability proportional to the squared distance to the
  // nearest centre so far. Stops early when every member equals a centre.
  std::vector<BinaryDescriptor> SeedCentres(const std::vector<uint32_t>& members,
                                            Rng* rng) const {
    const size_t n = members.size();
    const int k = options_.branching;
    const int trials = 2 + static_cast<int>(std::log(static_cast<double>(k)));
    std::vector<BinaryDescriptor> centres;
    centres.push_back(data_[members[static_cast<size_t>(
        rng->UniformInt(0, static_cast<int64_t>(n) - 1))]]);
    std::vector<double> d2(n), cumulative(n), candidate_d2(n), best_d2(n);
    for (size_t i = 0; i < n; ++i) {
      const double d = HammingDistance(data_[members[i]], centres[0]);
      d2[i] = d * d;
    }
    while (static_cast<int>(centres.size()) < k) {
      double total = 0.0;
      for (size_t i = 0; i < n; ++i) cumulative[i] = total += d2[i];
      if (total <= 0.0) break;
      double best_potential = std::numeric_limits<double>::infinity();
      size_t best = 0;
      for (int t = 0; t < trials; ++t) {
        const double r = rng->Uniform() * total;
        const size_t pick =
            std::min(n - 1, static_cast<size_t>(std::upper_bound(cumulative.begin(),
                                                                 cumulative.end(), r) -
                                                cumulative.begin()));
        double potential = 0.0;
        for (size_t i = 0; i < n; ++i) {
          const double d = HammingDistance(data_[members[i]], data_[members[pick]]);
          candidate_d2[i] = std::min(d2[i], d * d);
          potential += candidate_d2[i];
        }
        if (potential < best_potential) {
          best_potential = potential;
          best = pick;
          best_d2.swap(candidate_d2);
        }
      }
      centres.push_back(data_[members[best]]);
      d2.swap(best_d2);
    }
    return centres;
  }

  // Nearest centre of every member (ties to the first); true if any changed.
  bool Assign(const std::vector<uint32_t>& members,
              const std::vector<BinaryDescriptor>& centres,
              std::vector<int>* assignment) const {
    bool changed = false;
    for (size_t i = 0; i < members.size(); ++i) {
      int best = 0, best_distance = std::numeric_limits<int>::max();
      for (size_t c = 0; c < centres.size(); ++c) {
        const int d = HammingDistance(data_[members[i]], centres[c]);
        if (d < best_distance) {
          best_distance = d;
          best = static_cast<int>(c);
        }
      }
      if ((*assignment)[i] != best) changed = true;
      (*assignment)[i] = best;
    }
    return changed;
  }

  // Every centre becomes the bitwise majority of its members (a bit is set
  // when more than half of them have it); empty clusters keep their centre.
  void UpdateCentres(const std::vector<uint32_t>& members,
                     const std::vector<int>& assignment,
                     std::vector<BinaryDescriptor>* centres) const {
    const size_t k = centres->size();
    std::vector<std::array<int, 256>> ones(k);
    for (auto& o : ones) o.fill(0);
    std::vector<int> counts(k, 0);
    for (size_t i = 0; i < members.size(); ++i) {
      const size_t c = static_cast<size_t>(assignment[i]);
      ++counts[c];
      const BinaryDescriptor& x = data_[members[i]];
      for (int w = 0; w < 4; ++w) {
        for (int b = 0; b < 64; ++b) ones[c][w * 64 + b] += (x[w] >> b) & 1u;
      }
    }
    for (size_t c = 0; c < k; ++c) {
      if (counts[c] == 0) continue;
      BinaryDescriptor centre{};
      for (int w = 0; w < 4; ++w) {
        for (int b = 0; b < 64; ++b) {
          if (2 * ones[c][w * 64 + b] > counts[c]) centre[w] |= uint64_t{1} << b;
        }
      }
      (*centres)[c] = centre;
    }
  }

  const std::vector<BinaryDescriptor>& data_;
  Vocabulary::Options options_;
  std::vector<TrainNode> nodes_;
};

// ---------------------------------------------------------------------------
// File format, all integers and floats little-endian. Both versions begin
//   char[8]  magic "PTIVOCAB"
//   u32      version (Save writes 2; Load also reads 1)
//   u32      branching, depth, node_count (with the root), word_count,
//            training_images
// Version 2 stores the tree breadth-first, the order nodes have in memory:
// node 0 is the root, then come its children in order, then their children,
// level by level. The children of node i are then the next `count[i]` nodes
// not yet given a parent, so the child counts alone rebuild the tree.
//   u8[node_count]          child count of nodes 0 .. node_count - 1
//   u8[32][node_count - 1]  descriptor of nodes 1 .. node_count - 1
//   f32[word_count]         idf weight of every leaf, in node order (= word id)
//   u64                     FNV-1a hash of every byte before it
// 33 bytes per node and 4 per word: the shipped 10 x 5 tree takes 3.85 MiB.
// Version 1 stored for nodes 1 .. node_count - 1, in the trainer's order,
//   u32 parent (< the node's own index; siblings contiguous),
//   u8[32] descriptor, f32 weight (idf of a leaf, 0 for inner nodes),
// 40 bytes per node (4.2 MiB); Load renumbers such a tree breadth-first.

constexpr char kMagic[8] = {'P', 'T', 'I', 'V', 'O', 'C', 'A', 'B'};
constexpr uint32_t kVersion = 2;        // written by Save
constexpr uint32_t kOldestVersion = 1;  // still read by Load
constexpr size_t kHeaderBytes = 8 + 6 * 4;
constexpr size_t kV1NodeBytes = 4 + kDescriptorBytes + 4;
constexpr size_t kChecksumBytes = 8;

[[noreturn]] void Fail(const std::string& path, const std::string& field,
                       const std::string& what) {
  throw InputError(InputLocation{path, 0, 0, field}, what);
}

uint64_t Fnv1a(const char* data, size_t size) {
  uint64_t h = 14695981039346656037ULL;
  for (size_t i = 0; i < size; ++i) {
    h ^= static_cast<uint8_t>(data[i]);
    h *= 1099511628211ULL;
  }
  return h;
}

void PutU32(std::string* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

void PutU64(std::string* out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

void PutF32(std::string* out, float f) {
  uint32_t v = 0;
  std::memcpy(&v, &f, sizeof(v));
  PutU32(out, v);
}

// Sequential little-endian reads that name the field on truncation.
class Reader {
 public:
  Reader(const std::string& path, const std::string& data) : path_(path), data_(data) {}
  void Need(size_t bytes, const std::string& field) const {
    if (data_.size() - offset_ < bytes) {
      Fail(path_, field,
           "file truncated: needs " + std::to_string(bytes) + " more bytes at offset " +
               std::to_string(offset_) + ", file has " + std::to_string(data_.size()));
    }
  }
  uint32_t U32(const std::string& field) {
    Need(4, field);
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      v |= static_cast<uint32_t>(static_cast<uint8_t>(data_[offset_ + i])) << (8 * i);
    }
    offset_ += 4;
    return v;
  }
  uint64_t U64(const std::string& field) {
    const uint64_t lo = U32(field);
    const uint64_t hi = U32(field);
    return lo | (hi << 32);
  }
  float F32(const std::string& field) {
    const uint32_t v = U32(field);
    float f = 0.0f;
    std::memcpy(&f, &v, sizeof(f));
    return f;
  }
  const uint8_t* Bytes(size_t n, const std::string& field) {
    Need(n, field);
    const uint8_t* p = reinterpret_cast<const uint8_t*>(data_.data() + offset_);
    offset_ += n;
    return p;
  }
  size_t offset() const { return offset_; }

 private:
  const std::string& path_;
  const std::string& data_;
  size_t offset_ = 0;
};

// Nodes of a full tree of this shape, saturating at 2^40.
uint64_t MaxNodeCount(uint64_t branching, uint64_t depth) {
  uint64_t total = 1, level = 1;
  for (uint64_t l = 0; l < depth; ++l) {
    level = std::min<uint64_t>(level * branching, uint64_t{1} << 40);
    total = std::min<uint64_t>(total + level, uint64_t{1} << 40);
  }
  return total;
}

// The header fields after the version, checked.
struct Header {
  uint32_t branching = 0;
  uint32_t depth = 0;
  uint32_t node_count = 0;
  uint32_t word_count = 0;
  uint32_t training_images = 0;
};

Header ReadHeader(const std::string& path, Reader* in) {
  Header h;
  h.branching = in->U32("branching");
  h.depth = in->U32("depth");
  h.node_count = in->U32("node_count");
  h.word_count = in->U32("word_count");
  h.training_images = in->U32("training_images");
  if (h.branching < 2 || h.branching > uint32_t{Vocabulary::kMaxBranching}) {
    Fail(path, "branching",
         "must be in [2, " + std::to_string(Vocabulary::kMaxBranching) + "]");
  }
  if (h.depth < 1 || h.depth > 24) Fail(path, "depth", "must be in [1, 24]");
  if (h.node_count < 2 || h.node_count > MaxNodeCount(h.branching, h.depth)) {
    Fail(path, "node_count",
         std::to_string(h.node_count) + " out of range for branching " +
             std::to_string(h.branching) + " and depth " + std::to_string(h.depth));
  }
  if (h.word_count < 1 || h.word_count >= h.node_count) {
    Fail(path, "word_count", std::to_string(h.word_count) + " out of range");
  }
  if (h.training_images > static_cast<uint32_t>(std::numeric_limits<int>::max())) {
    Fail(path, "training_images", "out of range");
  }
  return h;
}

// Nodes as a file gives them: parent, descriptor and weight of every node
// (the root's unused), to be linked and checked by Vocabulary::LinkNodes.
struct FileNodes {
  explicit FileNodes(size_t n) : parent(n, 0), descriptor(n), weight(n, 0.0f) {}
  std::vector<NodeId> parent;
  std::vector<BinaryDescriptor> descriptor;
  std::vector<float> weight;
};

// Version 1 node records; LinkNodes checks the parents and weights.
FileNodes ReadNodesV1(const Header& h, Reader* in) {
  in->Need((size_t{h.node_count} - 1) * kV1NodeBytes, "nodes");
  FileNodes nodes(h.node_count);
  for (size_t i = 1; i < h.node_count; ++i) {
    nodes.parent[i] = in->U32("nodes.parent");
    nodes.descriptor[i] =
        ToBinaryDescriptor(in->Bytes(kDescriptorBytes, "nodes.descriptor"));
    nodes.weight[i] = in->F32("nodes.weight");
  }
  return nodes;
}

// Version 2 sections. The parents follow from the breadth-first child
// counts; the shape is checked here, where a bad count can be named: every
// node reached, at most `branching` children, none below `depth`, no child
// past node_count, as many leaves as words.
FileNodes ReadNodesV2(const std::string& path, const Header& h, Reader* in) {
  const size_t n = h.node_count;
  const uint8_t* counts = in->Bytes(n, "child_counts");
  auto field = [](size_t i) { return "child_counts[" + std::to_string(i) + "]"; };
  FileNodes nodes(n);
  std::vector<uint32_t> level(n, 0);
  std::vector<NodeId> leaves;
  size_t next = 1;  // first node not yet given a parent
  for (size_t i = 0; i < n; ++i) {
    if (i >= next) {
      Fail(path, "child_counts",
           "the child counts reach only " + std::to_string(next) + " of node_count " +
               std::to_string(n) + " nodes");
    }
    const size_t c = counts[i];
    if (c > h.branching) {
      Fail(path, field(i),
           std::to_string(c) + " children, more than branching " +
               std::to_string(h.branching));
    }
    if (c > n - next) {
      Fail(path, field(i), "children past node_count " + std::to_string(n));
    }
    if (c > 0 && level[i] >= h.depth) {
      Fail(path, field(i),
           "a node at level " + std::to_string(level[i]) +
               " has children: the tree is deeper than depth " + std::to_string(h.depth));
    }
    if (c == 0 && i > 0) leaves.push_back(static_cast<NodeId>(i));
    for (size_t child = next; child < next + c; ++child) {
      nodes.parent[child] = static_cast<NodeId>(i);
      level[child] = level[i] + 1;
    }
    next += c;
  }
  if (leaves.size() != h.word_count) {
    Fail(path, "word_count",
         "header says " + std::to_string(h.word_count) + " words, the tree has " +
             std::to_string(leaves.size()) + " leaves");
  }
  in->Need((n - 1) * kDescriptorBytes, "descriptors");
  for (size_t i = 1; i < n; ++i) {
    nodes.descriptor[i] = ToBinaryDescriptor(in->Bytes(kDescriptorBytes, "descriptors"));
  }
  in->Need(leaves.size() * sizeof(float), "weights");
  for (size_t w = 0; w < leaves.size(); ++w) {
    const float weight = in->F32("weights");
    if (!std::isfinite(weight) || weight < 0.0f) {
      Fail(path, "weights[" + std::to_string(w) + "]", "must be finite and >= 0");
    }
    nodes.weight[leaves[w]] = weight;
  }
  return nodes;
}

}  // namespace

BinaryDescriptor ToBinaryDescriptor(const uint8_t* bytes) {
  BinaryDescriptor d;
  std::memcpy(d.data(), bytes, kDescriptorBytes);
  return d;
}

int HammingDistance(const BinaryDescriptor& a, const BinaryDescriptor& b) {
  return PopCount64(a[0] ^ b[0]) + PopCount64(a[1] ^ b[1]) + PopCount64(a[2] ^ b[2]) +
         PopCount64(a[3] ^ b[3]);
}

bool Vocabulary::Options::Check() const {
  if (branching < 2 || branching > kMaxBranching || depth < 1 || max_iterations < 1) {
    return false;
  }
  double words = 1.0;
  for (int l = 0; l < depth; ++l) words *= branching;
  return words <= double(1 << 24);
}

Vocabulary Vocabulary::Train(const std::vector<cv::Mat>& descriptors_per_image,
                             const Options& options) {
  PTISIM_CHECK(options.Check()) << "invalid Vocabulary::Options";
  std::vector<BinaryDescriptor> data;
  int images_with_features = 0;
  for (const cv::Mat& d : descriptors_per_image) {
    if (d.empty()) continue;
    PTISIM_CHECK(d.type() == CV_8UC1 && d.cols == kDescriptorBytes)
        << "descriptors must be CV_8U rows of 32 bytes";
    ++images_with_features;
    for (int r = 0; r < d.rows; ++r)
      data.push_back(ToBinaryDescriptor(d.ptr<uint8_t>(r)));
  }
  if (data.empty()) {
    throw InputError(InputLocation{"", 0, 0, "descriptors"},
                     "no descriptors to train a vocabulary on");
  }
  PTISIM_CHECK(data.size() < (size_t{1} << 32)) << "too many descriptors";

  Vocabulary vocabulary;
  vocabulary.branching_ = options.branching;
  vocabulary.depth_ = options.depth;
  vocabulary.training_images_ = images_with_features;
  const std::vector<TrainNode> tree = KMajorityTree(data, options).Build();
  vocabulary.nodes_.resize(tree.size());
  for (size_t i = 0; i < tree.size(); ++i) {
    vocabulary.nodes_[i].parent = tree[i].parent;
    vocabulary.nodes_[i].descriptor = tree[i].descriptor;
  }
  vocabulary.LinkNodes("<training>");
  // Words are numbered after this, so that a saved copy numbers them alike.
  vocabulary.RenumberBreadthFirst();

  // Inverse document frequency, idf = log(N / n_i) (DBoW2 TF_IDF), counted
  // with the descent Transform uses, which may differ from the clustering's
  // last assignment. A word no training image reaches counts as seen once.
  std::vector<int> images_with_word(vocabulary.word_nodes_.size(), 0);
  std::vector<int> last_image(vocabulary.word_nodes_.size(), -1);
  int image = 0;
  for (const cv::Mat& d : descriptors_per_image) {
    if (d.empty()) continue;
    for (int r = 0; r < d.rows; ++r) {
      const WordId w = vocabulary.WordOf(ToBinaryDescriptor(d.ptr<uint8_t>(r)));
      if (last_image[w] != image) {
        last_image[w] = image;
        ++images_with_word[w];
      }
    }
    ++image;
  }
  for (size_t w = 0; w < vocabulary.word_nodes_.size(); ++w) {
    vocabulary.nodes_[vocabulary.word_nodes_[w]].weight = static_cast<float>(std::log(
        static_cast<double>(images_with_features) / std::max(1, images_with_word[w])));
  }
  return vocabulary;
}

void Vocabulary::LinkNodes(const std::string& source) {
  auto fail = [&](const std::string& field, const std::string& what) {
    throw InputError(InputLocation{source, 0, 0, field}, what);
  };
  if (nodes_.size() < 2) fail("node_count", "a vocabulary needs at least one word");
  for (Node& n : nodes_) {
    n.first_child = 0;
    n.num_children = 0;
  }
  nodes_[0].parent = 0;
  nodes_[0].level = 0;
  for (size_t i = 1; i < nodes_.size(); ++i) {
    // Field names are only built for the message: this loop runs per node.
    auto field = [i](const char* name) {
      return "nodes[" + std::to_string(i) + "]." + name;
    };
    const NodeId p = nodes_[i].parent;
    if (p >= i) {
      fail(field("parent"), "parent " + std::to_string(p) + " does not precede the node");
    }
    Node& parent = nodes_[p];
    if (parent.num_children == 0) {
      parent.first_child = static_cast<NodeId>(i);
    } else if (parent.first_child + static_cast<NodeId>(parent.num_children) != i) {
      fail(field("parent"),
           "children of node " + std::to_string(p) + " are not contiguous");
    }
    if (++parent.num_children > branching_) {
      fail(field("parent"), "node " + std::to_string(p) + " has more than " +
                                std::to_string(branching_) + " children");
    }
    nodes_[i].level = parent.level + 1;
    if (nodes_[i].level > depth_) {
      fail(field("parent"), "node deeper than depth " + std::to_string(depth_));
    }
    if (!std::isfinite(nodes_[i].weight) || nodes_[i].weight < 0.0f) {
      fail(field("weight"), "weight must be finite and >= 0");
    }
  }
  word_nodes_.clear();
  for (size_t i = 1; i < nodes_.size(); ++i) {
    if (nodes_[i].num_children == 0) {
      nodes_[i].word = static_cast<WordId>(word_nodes_.size());
      word_nodes_.push_back(static_cast<NodeId>(i));
    }
  }
}

void Vocabulary::RenumberBreadthFirst() {
  // Visiting order of a breadth-first traversal; children in their order.
  std::vector<NodeId> order;
  order.reserve(nodes_.size());
  order.push_back(0);
  for (size_t i = 0; i < order.size(); ++i) {
    const Node& n = nodes_[order[i]];
    for (int c = 0; c < n.num_children; ++c) {
      order.push_back(n.first_child + static_cast<NodeId>(c));
    }
  }
  PTISIM_CHECK(order.size() == nodes_.size()) << "tree not linked";
  std::vector<NodeId> new_id(nodes_.size());
  for (size_t i = 0; i < order.size(); ++i) new_id[order[i]] = static_cast<NodeId>(i);
  std::vector<Node> renumbered(nodes_.size());
  for (size_t i = 0; i < order.size(); ++i) {
    renumbered[i] = nodes_[order[i]];
    renumbered[i].parent = new_id[renumbered[i].parent];
  }
  nodes_.swap(renumbered);
  LinkNodes("<renumbering>");
}

NodeId Vocabulary::Descend(const BinaryDescriptor& descriptor, int level,
                           NodeId* node_at_level) const {
  NodeId node = 0;
  if (node_at_level != nullptr && level <= 0) *node_at_level = 0;
  while (nodes_[node].num_children > 0) {
    const Node& n = nodes_[node];
    NodeId best = n.first_child;
    int best_distance = std::numeric_limits<int>::max();
    for (int c = 0; c < n.num_children; ++c) {
      const NodeId child = n.first_child + static_cast<NodeId>(c);
      const int d = HammingDistance(descriptor, nodes_[child].descriptor);
      if (d < best_distance) {
        best_distance = d;
        best = child;
      }
    }
    node = best;
    if (node_at_level != nullptr && nodes_[node].level == level) *node_at_level = node;
  }
  if (node_at_level != nullptr && nodes_[node].level < level) *node_at_level = node;
  return node;
}

WordId Vocabulary::WordOf(const BinaryDescriptor& descriptor) const {
  PTISIM_CHECK(!empty()) << "empty vocabulary";
  return nodes_[Descend(descriptor, 0, nullptr)].word;
}

double Vocabulary::WordWeight(WordId word) const {
  PTISIM_CHECK(word < word_nodes_.size()) << "word " << word << " out of range";
  return nodes_[word_nodes_[word]].weight;
}

void Vocabulary::Transform(const cv::Mat& descriptors, BowVector* bow,
                           FeatureVector* features, int levels_up) const {
  PTISIM_CHECK(!empty()) << "empty vocabulary";
  PTISIM_CHECK(levels_up >= 0) << "levels_up must be >= 0";
  PTISIM_CHECK(descriptors.empty() ||
               (descriptors.type() == CV_8UC1 && descriptors.cols == kDescriptorBytes))
      << "descriptors must be CV_8U rows of 32 bytes";
  const int level = std::max(0, depth_ - levels_up);
  std::vector<BowEntry> entries;
  std::vector<std::pair<NodeId, int>> node_features;
  entries.reserve(static_cast<size_t>(descriptors.rows));
  node_features.reserve(static_cast<size_t>(descriptors.rows));
  for (int r = 0; r < descriptors.rows; ++r) {
    NodeId at_level = 0;
    const Node& leaf = nodes_[Descend(ToBinaryDescriptor(descriptors.ptr<uint8_t>(r)),
                                      level, &at_level)];
    // Term frequency by accumulation: each occurrence adds the word's idf,
    // then L1 normalisation (DBoW2 TF_IDF). Words in every image (idf 0)
    // carry no information and are left out, as DBoW2 does.
    if (leaf.weight > 0.0f) entries.push_back(BowEntry{leaf.word, leaf.weight});
    node_features.emplace_back(at_level, r);
  }
  if (bow != nullptr) *bow = MakeBowVector(std::move(entries));
  if (features != nullptr) {
    std::sort(node_features.begin(), node_features.end());
    features->clear();
    for (const auto& [node, feature] : node_features) {
      if (features->empty() || features->back().node != node) {
        features->push_back(FeatureNode{node, {}});
      }
      features->back().feature_indices.push_back(feature);
    }
  }
}

std::string Vocabulary::Dbow2Text() const {
  PTISIM_CHECK(!empty()) << "cannot export an empty vocabulary";
  // DBoW2's ScoringType and WeightingType enums start at L1_NORM and TF_IDF.
  constexpr int kL1Norm = 0, kTfIdf = 0;
  std::string out = std::to_string(branching_) + " " + std::to_string(depth_) + "  " +
                    std::to_string(kL1Norm) + " " + std::to_string(kTfIdf) + "\n";
  out.reserve(nodes_.size() * 140);
  char weight[32];
  for (size_t i = 1; i < nodes_.size(); ++i) {
    const Node& node = nodes_[i];
    out += std::to_string(node.parent) + (node.num_children == 0 ? " 1" : " 0");
    const auto* bytes = reinterpret_cast<const uint8_t*>(node.descriptor.data());
    for (int b = 0; b < kDescriptorBytes; ++b) out += " " + std::to_string(bytes[b]);
    // 9 significant digits give the float weight back exactly.
    std::snprintf(weight, sizeof(weight), " %.9g\n", static_cast<double>(node.weight));
    out += weight;
  }
  return out;
}

void Vocabulary::Save(const std::string& path) const {
  PTISIM_CHECK(!empty()) << "cannot save an empty vocabulary";
  PTISIM_CHECK(branching_ <= kMaxBranching) << "branching over " << kMaxBranching;
  const size_t n = nodes_.size();
  std::string out;
  out.reserve(kHeaderBytes + n + (n - 1) * kDescriptorBytes +
              word_nodes_.size() * sizeof(float) + kChecksumBytes);
  out.append(kMagic, sizeof(kMagic));
  PutU32(&out, kVersion);
  PutU32(&out, static_cast<uint32_t>(branching_));
  PutU32(&out, static_cast<uint32_t>(depth_));
  PutU32(&out, static_cast<uint32_t>(n));
  PutU32(&out, static_cast<uint32_t>(word_nodes_.size()));
  PutU32(&out, static_cast<uint32_t>(training_images_));
  // Nodes are in breadth-first order in memory (Train and Load renumber), so
  // they go out in index order; the check guards that invariant.
  NodeId next = 1;
  for (const Node& node : nodes_) {
    PTISIM_CHECK(node.num_children == 0 || node.first_child == next)
        << "nodes not in breadth-first order";
    next += static_cast<NodeId>(node.num_children);
    out.push_back(static_cast<char>(node.num_children));
  }
  for (size_t i = 1; i < n; ++i) {
    out.append(reinterpret_cast<const char*>(nodes_[i].descriptor.data()),
               kDescriptorBytes);
  }
  for (const NodeId node : word_nodes_) PutF32(&out, nodes_[node].weight);
  PutU64(&out, Fnv1a(out.data(), out.size()));

  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream file(tmp, std::ios::binary);
    file.write(out.data(), static_cast<std::streamsize>(out.size()));
    if (!file) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      Fail(path, "", "cannot write file");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    Fail(path, "", "cannot write file");
  }
}

Vocabulary Vocabulary::Load(const std::string& path) {
  RequireRegularFile(path);  // a FIFO would block open() forever
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  if (!file) Fail(path, "", "cannot open file");
  std::string data(static_cast<size_t>(std::max<std::streamoff>(0, file.tellg())), '\0');
  file.seekg(0);
  if (!file.read(data.data(), static_cast<std::streamsize>(data.size()))) {
    Fail(path, "", "cannot read file");
  }

  Reader in(path, data);
  if (std::memcmp(in.Bytes(sizeof(kMagic), "magic"), kMagic, sizeof(kMagic)) != 0) {
    Fail(path, "magic", "not a PTI-Sim vocabulary file");
  }
  const uint32_t version = in.U32("version");
  if (version < kOldestVersion || version > kVersion) {
    Fail(path, "version",
         "unsupported version " + std::to_string(version) + " (reads " +
             std::to_string(kOldestVersion) + " to " + std::to_string(kVersion) + ")");
  }
  const Header h = ReadHeader(path, &in);
  const FileNodes nodes = version == 1 ? ReadNodesV1(h, &in) : ReadNodesV2(path, h, &in);
  const size_t hashed_bytes = in.offset();
  const uint64_t checksum = in.U64("checksum");
  if (in.offset() != data.size()) {
    Fail(path, "checksum",
         std::to_string(data.size() - in.offset()) +
             " unexpected bytes after the checksum");
  }

  Vocabulary vocabulary;
  vocabulary.branching_ = static_cast<int>(h.branching);
  vocabulary.depth_ = static_cast<int>(h.depth);
  vocabulary.training_images_ = static_cast<int>(h.training_images);
  vocabulary.nodes_.resize(h.node_count);
  for (size_t i = 1; i < h.node_count; ++i) {
    Node& n = vocabulary.nodes_[i];
    n.parent = nodes.parent[i];
    n.descriptor = nodes.descriptor[i];
    n.weight = nodes.weight[i];
  }
  vocabulary.LinkNodes(path);
  if (vocabulary.word_nodes_.size() != h.word_count) {
    Fail(path, "word_count",
         "header says " + std::to_string(h.word_count) + " words, tree has " +
             std::to_string(vocabulary.word_nodes_.size()));
  }
  if (Fnv1a(data.data(), hashed_bytes) != checksum) {
    Fail(path, "checksum", "mismatch: the file is corrupt");
  }
  // A version 1 tree is in the trainer's order; a version 2 one already is
  // breadth-first.
  if (version == 1) vocabulary.RenumberBreadthFirst();
  return vocabulary;
}

}  // namespace ptisim::slam
