#pragma once
// The association of a run's mapped objects with the surveyed ones, kept
// current as the object map changes. MatchObjects runs again after every
// batch, not only when an object appears: fusion keeps moving the objects,
// and a pair that fitted when it was found can stop fitting later (seed 15
// of the default orbit: a misplaced copy of one string, taken for its
// neighbour, drifted 20 cm from it while the set of objects stayed the same).

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slam/geo/gnss_prior.h"
#include "slam/geo/object_matching.h"
#include "slam/geo/survey.h"

namespace ptisim::slam {

class SurveyAssociation {
 public:
  // Maps an object id given to an earlier Update to the id the object lives
  // on as now (the object map merges copies); 0 once it is gone.
  using CurrentId = std::function<int(int)>;

  // Survey indices of the pairs refer to `survey.objects`; only the objects
  // of class `class_name` take part ("" for all).
  SurveyAssociation(const Survey& survey, const std::string& class_name,
                    const ObjectMatchingOptions& options,
                    const GnssPriorOptions& gnss_options = {});

  // Re-associates the objects as they are now: `ids[k]` at `slam_world[k]`.
  // A good association is replaced only by a good one; a failed one (say an
  // ambiguity) keeps it. Returns true when the new association drops or
  // changes a pair of the one it replaces: what was fitted on the old pairs
  // no longer holds. Pairs merely added do not count, nor a pair moving to a
  // copy of its object (ObjectMatchingOptions::copy_m, as in MatchObjects).
  // With `gnss` (fixes in the survey's ENU frame), an ambiguous answer may be
  // resolved by them (ResolveWithGnss) when the GNSS options enable it. An
  // association the fixes chose is held only while they back it: when a
  // later answer fails, the held pairs are refitted on the objects as now,
  // and if the fixes rule that track out (Disagreement), the association is
  // withdrawn (not ok, `reason` says why; returns true).
  bool Update(const std::vector<int>& ids, const std::vector<Eigen::Vector3d>& slam_world,
              const CurrentId& current_id, const GnssEvidence* gnss = nullptr);

  // The latest association (MatchObjects' answer: indices of the last
  // Update's objects and of the class's surveyed objects, in survey order).
  const ObjectMatch& match() const { return match_; }
  // Object id (as now) -> survey index, while the association is good. An
  // object that two paired objects merged into is left out.
  std::map<int, int> SurveyOfObject(const CurrentId& current_id) const;
  // Associations withdrawn because the fixes no longer backed them, and the
  // last one's Disagreement ("" if none).
  int withdrawals() const { return withdrawals_; }
  const std::string& last_withdrawal() const { return last_withdrawal_; }

 private:
  // Why the fixes rule out the held association's pairs refitted on the
  // objects as now; "" when they do not, or cannot tell.
  std::string HeldChoiceDisagreement(const std::vector<int>& ids,
                                     const std::vector<Eigen::Vector3d>& slam_world,
                                     const CurrentId& current_id,
                                     const GnssEvidence& gnss) const;

  std::vector<Eigen::Vector3d> survey_enu_;  // of the class's objects
  std::vector<int> survey_index_;            // their indices in the survey
  ObjectMatchingOptions options_;
  GnssPriorOptions gnss_options_;
  ObjectMatch match_;
  std::vector<std::pair<int, int>> pairs_;  // match_ as (object id, survey index)
  int withdrawals_ = 0;
  std::string last_withdrawal_;
};

}  // namespace ptisim::slam
