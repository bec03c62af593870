#include "slam/bow/keyframe_database.h"

#include <algorithm>
#include <cmath>

#include "slam/core/check.h"
#include "slam/bow/vocabulary.h"

namespace ptisim::slam {

void KeyframeDatabase::Add(uint64_t id, const BowVector& bow) {
  PTISIM_CHECK(bows_.count(id) == 0) << "keyframe " << id << " already in the database";
  PTISIM_CHECK(IsSortedBowVector(bow)) << "BowVector not sorted by word";
  if (!bow.empty() && bow.back().word >= postings_.size()) {
    postings_.resize(static_cast<size_t>(bow.back().word) + 1);
  }
  for (const BowEntry& e : bow) postings_[e.word].push_back(Posting{id, e.weight});
  bows_.emplace(id, bow);
}

void KeyframeDatabase::Erase(uint64_t id, const BowVector& bow) {
  PTISIM_CHECK(bows_.count(id) == 1) << "keyframe " << id << " not in the database";
  for (const BowEntry& e : bow) {
    if (e.word >= postings_.size()) continue;
    std::vector<Posting>& list = postings_[e.word];
    list.erase(std::remove_if(list.begin(), list.end(),
                              [id](const Posting& p) { return p.id == id; }),
               list.end());
  }
  bows_.erase(id);
}

void KeyframeDatabase::Clear() {
  postings_.clear();
  bows_.clear();
}

std::vector<DatabaseCandidate> KeyframeDatabase::Query(
    const BowVector& bow, const std::function<bool(uint64_t)>& exclude,
    double min_shared_ratio) const {
  // Words in common with every keyframe met in the posting lists of the
  // query's words (ORB-SLAM DetectLoopCandidates, first step). `exclude` is
  // asked once per keyframe; -1 marks an excluded one.
  std::unordered_map<uint64_t, int> shared;
  for (const BowEntry& e : bow) {
    if (e.word >= postings_.size()) continue;
    for (const Posting& p : postings_[e.word]) {
      auto [it, inserted] = shared.emplace(p.id, 0);
      if (inserted && exclude && exclude(p.id)) it->second = -1;
      if (it->second >= 0) ++it->second;
    }
  }
  int max_shared = 0;
  for (const auto& [id, count] : shared) max_shared = std::max(max_shared, count);
  if (max_shared == 0) return {};
  // Only keyframes with enough words in common are scored (ORB-SLAM keeps
  // those with more than 0.8 of the maximum).
  const int min_shared =
      std::max(1, static_cast<int>(std::ceil(min_shared_ratio * max_shared - 1e-9)));
  std::vector<DatabaseCandidate> candidates;
  for (const auto& [id, count] : shared) {
    if (count < min_shared) continue;
    candidates.push_back(
        DatabaseCandidate{id, count, Vocabulary::Score(bow, bows_.at(id))});
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const DatabaseCandidate& a, const DatabaseCandidate& b) {
              if (a.score != b.score) return a.score > b.score;
              return a.id < b.id;
            });
  return candidates;
}

}  // namespace ptisim::slam
