#pragma once
// Keyframe database for place recognition: an inverted index from each word
// to the keyframes whose bag of words contains it, so that a query only looks
// at keyframes sharing words with it (Mur-Artal et al., ORB-SLAM, T-RO 2015,
// Section III-F; Galvez-Lopez and Tardos, T-RO 2012, Section V). Grouping
// candidates by covisibility is left to the caller (the loop closer).

#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "slam/bow/bow_vector.h"

namespace ptisim::slam {

// A keyframe sharing words with a query.
struct DatabaseCandidate {
  uint64_t id = 0;       // keyframe id
  int shared_words = 0;  // words in common with the query
  double score = 0.0;    // Vocabulary::Score with the query, in [0, 1]
};

class KeyframeDatabase {
 public:
  // Indexes keyframe `id` under every word of `bow`; the id must be new.
  void Add(uint64_t id, const BowVector& bow);

  // Removes keyframe `id`, which must be present; `bow` is the vector it was
  // added with (it names the posting lists to clean).
  void Erase(uint64_t id, const BowVector& bow);

  // Keyframes sharing words with `bow`, skipping those for which `exclude`
  // (may be empty) returns true, keeping those with at least
  // min_shared_ratio * (the most shared words of any candidate), sorted by
  // decreasing score, then increasing id.
  std::vector<DatabaseCandidate> Query(const BowVector& bow,
                                       const std::function<bool(uint64_t)>& exclude,
                                       double min_shared_ratio = 0.8) const;

  // True when keyframe `id` is in the database.
  bool Contains(uint64_t id) const { return bows_.count(id) > 0; }
  // Number of keyframes.
  int size() const { return static_cast<int>(bows_.size()); }
  // Removes every keyframe.
  void Clear();

 private:
  // One keyframe in a word's posting list.
  struct Posting {
    uint64_t id = 0;      // keyframe id
    double weight = 0.0;  // the word's weight in that keyframe's bag of words
  };

  std::vector<std::vector<Posting>> postings_;    // word -> keyframes, by insertion
  std::unordered_map<uint64_t, BowVector> bows_;  // keyframe -> its bag of words
};

}  // namespace ptisim::slam
