// ptisim eval: trajectory accuracy of an estimate against the truth, both
// TUM trajectory files: ATE in the layout of the PTI-SLAM paper's Table 2
// (with the paper's rows beside ours) and RPE; optionally as JSON.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "slam/core/error.h"
#include "slam/core/json_text.h"
#include "slam/core/output_dir.h"
#include "slam/core/sequence.h"
#include "slam/core/text_file.h"
#include "slam/eval/association.h"
#include "slam/eval/report.h"
#include "slam/eval/trajectory_alignment.h"
#include "slam/eval/trajectory_error.h"
#include "tools/ptisim/common.h"

namespace ptisim::tools {
namespace {

struct EvalOptions {
  std::string estimate;        // TUM trajectory of the estimate
  std::string truth;           // TUM trajectory of the ground truth
  std::string align = "sim3";  // none, se3 or sim3
  double max_dt_ms = 10.0;     // association tolerance
  double rpe_delta_s = 1.0;    // RPE step; 0 skips RPE
  bool interpolate = false;    // interpolate the truth at estimate times
  std::string json;            // JSON report path, "" for none
  bool force = false;          // replace an existing JSON file
};

std::vector<slam::StampedPose> ReadTrajectory(const std::string& path,
                                              const std::string& option) {
  std::vector<slam::StampedPose> poses = slam::ReadTumTrajectory(path);
  if (poses.empty()) {
    throw slam::InputError(slam::InputLocation{path, 0, 0, option},
                           "no poses (expected lines 't tx ty tz qx qy qz qw')");
  }
  return poses;
}

void Run(const EvalOptions& o) {
  const slam::Alignment alignment = slam::ParseAlignment(o.align, "--align");
  // The RPE step is 0 or non-zero but bounded (--max-dt-ms is checked by its
  // option): the nanosecond conversions stay finite.
  if (!(o.rpe_delta_s == 0.0 || (o.rpe_delta_s >= 1e-6 && o.rpe_delta_s <= 1e6))) {
    throw slam::InputError("--rpe-delta-s: must be 0 (skip RPE) or in [1e-6, 1e6] s");
  }
  if (!o.json.empty())
    slam::CheckWritableFile({o.json, o.force, {o.estimate, o.truth}, "--json"});
  const auto estimate = ReadTrajectory(o.estimate, "--estimate");
  const auto truth = ReadTrajectory(o.truth, "--truth");

  slam::AssociationOptions association;
  association.max_dt_ns = slam::SecondsToNs(o.max_dt_ms * 1e-3);
  association.interpolate_truth = o.interpolate;
  const auto matches = slam::AssociateByTime(estimate, truth, association);
  if (matches.empty()) {
    throw slam::InputError(
        "no estimated pose matches a truth pose in time (timestamps do not overlap?): " +
        slam::DescribeTimeRanges(estimate, truth, association.max_dt_ns));
  }
  std::printf("%s: %zu poses, %s: %zu poses, %zu matched\n", o.estimate.c_str(),
              estimate.size(), o.truth.c_str(), truth.size(), matches.size());
  const slam::AteResult ate = slam::ComputeAte(matches, alignment);
  if (!ate.ok()) throw slam::InputError("cannot compute the ATE: " + ate.failure);
  std::fputs(slam::FormatAteTable(ate).c_str(), stdout);

  nlohmann::json report;
  report["estimate"] = o.estimate;
  report["truth"] = o.truth;
  report["ate"][o.align] = slam::ToJson(ate);
  if (o.rpe_delta_s > 0.0) {
    const slam::RpeResult rpe =
        slam::ComputeRpe(matches, slam::SecondsToNs(o.rpe_delta_s), alignment);
    std::fputs(("\n" + slam::FormatRpeTable(rpe)).c_str(), stdout);
    report["rpe"][o.align] = slam::ToJson(rpe);
  }
  if (!o.json.empty()) {
    slam::WriteTextFile(o.json, slam::JsonText(report));
    std::printf("wrote %s\n", o.json.c_str());
  }
}

}  // namespace

void AddEvalCommand(CLI::App* app) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* cmd = app->add_subcommand(
      "eval",
      "Trajectory accuracy of an estimate against ground truth (TUM files): ATE as in "
      "the paper's Table 2, and RPE");
  cmd->add_option("--estimate", o->estimate,
                  "estimated trajectory, TUM format (t tx ty tz qx qy qz qw)")
      ->required();
  cmd->add_option("--truth", o->truth, "ground-truth trajectory, TUM format")->required();
  cmd->add_option("--align", o->align,
                  "alignment before comparing (sim3 for monocular scale)")
      ->check(CLI::IsMember(slam::AlignmentNames()))
      ->capture_default_str();
  cmd->add_option("--max-dt-ms", o->max_dt_ms,
                  "largest timestamp difference for matching poses, ms")
      ->check(FiniteRange(0.0, 1e9, "ms"))
      ->capture_default_str();
  cmd->add_option("--rpe-delta-s", o->rpe_delta_s,
                  "time step of the relative pose error, s (0 skips RPE)")
      ->capture_default_str();
  cmd->add_flag("--interpolate", o->interpolate,
                "interpolate the truth at estimate times instead of nearest match");
  cmd->add_option("--json", o->json, "also write the results to this JSON file");
  cmd->add_flag("--force", o->force, "replace an existing --json file");
  cmd->callback([o] { Run(*o); });
}

}  // namespace ptisim::tools
