#include "slam/bow/keyframe_database.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "slam/core/random.h"
#include "slam/bow/vocabulary.h"
#include "tests/slam/bow/synthetic_descriptors.h"

namespace ptisim::slam {
namespace {

using testing::ClusterMembers;
using testing::NoisyCopy;
using testing::RandomDescriptors;

// A bag of `n` random words out of `vocabulary_size` with random weights.
BowVector RandomBow(int n, int vocabulary_size, Rng* rng) {
  std::vector<BowEntry> entries;
  for (int i = 0; i < n; ++i) {
    entries.push_back(
        BowEntry{static_cast<WordId>(rng->UniformInt(0, vocabulary_size - 1)),
                 rng->Uniform(0.1, 1.0)});
  }
  return MakeBowVector(entries);
}

// What Query must return, by brute force over all keyframes.
std::vector<DatabaseCandidate> BruteForce(const std::vector<BowVector>& keyframes,
                                          const BowVector& query,
                                          const std::function<bool(uint64_t)>& exclude,
                                          double ratio) {
  std::vector<DatabaseCandidate> all;
  int max_shared = 0;
  for (size_t id = 0; id < keyframes.size(); ++id) {
    if (keyframes[id].empty() || (exclude && exclude(id))) continue;
    const int shared = SharedWordCount(query, keyframes[id]);
    if (shared == 0) continue;
    max_shared = std::max(max_shared, shared);
    all.push_back(DatabaseCandidate{id, shared, L1Score(query, keyframes[id])});
  }
  std::vector<DatabaseCandidate> kept;
  for (const DatabaseCandidate& c : all) {
    if (c.shared_words >= ratio * max_shared - 1e-9) kept.push_back(c);
  }
  std::sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) {
    return a.score != b.score ? a.score > b.score : a.id < b.id;
  });
  return kept;
}

void ExpectSameCandidates(const std::vector<DatabaseCandidate>& got,
                          const std::vector<DatabaseCandidate>& expected) {
  ASSERT_EQ(got.size(), expected.size());
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].id, expected[i].id) << "rank " << i;
    EXPECT_EQ(got[i].shared_words, expected[i].shared_words) << "rank " << i;
    EXPECT_DOUBLE_EQ(got[i].score, expected[i].score) << "rank " << i;
  }
}

TEST(KeyframeDatabase, QueryMatchesBruteForce) {
  Rng rng(1);
  std::vector<BowVector> keyframes;
  KeyframeDatabase db;
  for (uint64_t id = 0; id < 60; ++id) {
    keyframes.push_back(RandomBow(40, 300, &rng));
    db.Add(id, keyframes.back());
  }
  EXPECT_EQ(db.size(), 60);
  for (int q = 0; q < 10; ++q) {
    const BowVector query = RandomBow(60, 300, &rng);
    for (const double ratio : {0.0, 0.5, 0.8, 1.0}) {
      ExpectSameCandidates(db.Query(query, nullptr, ratio),
                           BruteForce(keyframes, query, nullptr, ratio));
    }
    const auto odd = [](uint64_t id) { return id % 2 == 1; };
    ExpectSameCandidates(db.Query(query, odd), BruteForce(keyframes, query, odd, 0.8));
  }
}

TEST(KeyframeDatabase, RevisitedPlaceRanksFirstUnlessExcluded) {
  // Keyframes are images of 30 places, each place a set of clusters; the
  // query is a noisy re-observation of place 17.
  Rng rng(4);
  const cv::Mat centres = RandomDescriptors(600, &rng);
  std::vector<cv::Mat> images;
  for (int place = 0; place < 30; ++place) {
    cv::Mat image;
    for (int c = 0; c < 25; ++c) {
      image.push_back(ClusterMembers(
          centres, static_cast<int>(rng.UniformInt(0, centres.rows - 1)), 4, 3, &rng));
    }
    images.push_back(image);
  }
  Vocabulary::Options options;
  options.branching = 8;
  options.depth = 3;
  const Vocabulary vocabulary = Vocabulary::Train(images, options);
  KeyframeDatabase db;
  std::vector<BowVector> bows(images.size());
  for (size_t id = 0; id < images.size(); ++id) {
    vocabulary.Transform(images[id], &bows[id], nullptr);
    db.Add(100 + id, bows[id]);
  }
  BowVector query;
  vocabulary.Transform(NoisyCopy(images[17], 4, &rng), &query, nullptr);

  std::vector<DatabaseCandidate> found = db.Query(query, nullptr);
  ASSERT_FALSE(found.empty());
  EXPECT_EQ(found[0].id, 117u);
  EXPECT_GT(found[0].score, 0.5);
  for (size_t i = 1; i < found.size(); ++i) EXPECT_LT(found[i].score, found[0].score);

  // Excluding it (e.g. the current keyframe's neighbours) removes it; the
  // ratio then applies to the best remaining keyframe.
  found = db.Query(
      query, [](uint64_t id) { return id == 117; }, 0.0);
  for (const DatabaseCandidate& c : found) EXPECT_NE(c.id, 117u);
  for (const DatabaseCandidate& c : found) EXPECT_LT(c.score, 0.3);

  // Erased keyframes are never returned again.
  db.Erase(117, bows[17]);
  EXPECT_FALSE(db.Contains(117));
  EXPECT_EQ(db.size(), 29);
  for (const DatabaseCandidate& c : db.Query(query, nullptr, 0.0)) EXPECT_NE(c.id, 117u);
}

TEST(KeyframeDatabase, TiesAreOrderedById) {
  const BowVector bow = MakeBowVector({{3, 1.0}, {7, 1.0}});
  KeyframeDatabase db;
  for (const uint64_t id : {42u, 5u, 17u}) db.Add(id, bow);
  db.Add(9, MakeBowVector({{3, 1.0}, {8, 1.0}}));
  const std::vector<DatabaseCandidate> found = db.Query(bow, nullptr, 0.0);
  ASSERT_EQ(found.size(), 4u);
  EXPECT_EQ(found[0].id, 5u);
  EXPECT_EQ(found[1].id, 17u);
  EXPECT_EQ(found[2].id, 42u);
  EXPECT_EQ(found[3].id, 9u);
  EXPECT_DOUBLE_EQ(found[0].score, 1.0);
  EXPECT_DOUBLE_EQ(found[3].score, 0.5);
  EXPECT_EQ(found[3].shared_words, 1);
  // With the default ratio 0.8 the keyframe sharing 1 of 2 words is dropped.
  EXPECT_EQ(db.Query(bow, nullptr).size(), 3u);
  // Nothing in common: nothing found.
  EXPECT_TRUE(db.Query(MakeBowVector({{100, 1.0}}), nullptr).empty());
  db.Clear();
  EXPECT_EQ(db.size(), 0);
  EXPECT_TRUE(db.Query(bow, nullptr).empty());
}

}  // namespace
}  // namespace ptisim::slam
