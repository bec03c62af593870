#include "slam/bow/bow_vector.h"

#include <algorithm>
#include <cmath>

namespace ptisim::slam {

BowVector MakeBowVector(std::vector<BowEntry> entries) {
  std::sort(entries.begin(), entries.end(),
            [](const BowEntry& a, const BowEntry& b) { return a.word < b.word; });
  BowVector bow;
  bow.reserve(entries.size());
  for (const BowEntry& e : entries) {
    if (!bow.empty() && bow.back().word == e.word) {
      bow.back().weight += e.weight;
    } else {
      bow.push_back(e);
    }
  }
  bow.erase(std::remove_if(bow.begin(), bow.end(),
                           [](const BowEntry& e) { return !(e.weight > 0.0); }),
            bow.end());
  const double norm = L1Norm(bow);
  if (norm > 0.0) {
    for (BowEntry& e : bow) e.weight /= norm;
  }
  return bow;
}

bool IsSortedBowVector(const BowVector& bow) {
  for (size_t i = 0; i < bow.size(); ++i) {
    if (!(bow[i].weight > 0.0)) return false;
    if (i > 0 && bow[i - 1].word >= bow[i].word) return false;
  }
  return true;
}

double L1Norm(const BowVector& bow) {
  double sum = 0.0;
  for (const BowEntry& e : bow) sum += std::abs(e.weight);
  return sum;
}

double L1Score(const BowVector& a, const BowVector& b) {
  if (a.empty() || b.empty()) return 0.0;
  // |a - b|_1 over the union of words by a merge walk (both sorted by word).
  double distance = 0.0;
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i].word == b[j].word) {
      distance += std::abs(a[i++].weight - b[j++].weight);
    } else if (a[i].word < b[j].word) {
      distance += std::abs(a[i++].weight);
    } else {
      distance += std::abs(b[j++].weight);
    }
  }
  for (; i < a.size(); ++i) distance += std::abs(a[i].weight);
  for (; j < b.size(); ++j) distance += std::abs(b[j].weight);
  return std::clamp(1.0 - 0.5 * distance, 0.0, 1.0);
}

int SharedWordCount(const BowVector& a, const BowVector& b) {
  int shared = 0;
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i].word == b[j].word) {
      ++shared;
      ++i;
      ++j;
    } else if (a[i].word < b[j].word) {
      ++i;
    } else {
      ++j;
    }
  }
  return shared;
}

}  // namespace ptisim::slam
