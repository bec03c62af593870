#include "slam/eval/report.h"

#include <gtest/gtest.h>

#include "slam/eval/paper_reference.h"
#include "tests/slam/eval/synthetic_trajectory.h"

namespace ptisim::slam {
namespace {

AteResult OffsetAte() {
  const auto truth = testing::MakeOrbit(50);
  auto estimate = truth;
  for (StampedPose& p : estimate)
    p.world_from_cam.translation += Eigen::Vector3d(0.3, -0.4, 1.2);
  return ComputeAte(estimate, truth, Alignment::kNone);
}

TEST(ToJson, ErrorStatsKeysCarryTheUnit) {
  const ErrorStats s = Summarize({1, 2, 3});
  const nlohmann::json j = ToJson(s);
  for (const char* key : {"rmse_m", "mean_m", "median_m", "max_m", "min_m", "sd_m"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_DOUBLE_EQ(j["median_m"].get<double>(), 2.0);
  EXPECT_EQ(j["count"].get<int>(), 3);
  EXPECT_TRUE(ToJson(s, "ms").contains("rmse_ms"));
}

TEST(ToJson, AteHasResultantAtTopAndAxesBelow) {
  const nlohmann::json j = ToJson(OffsetAte());
  EXPECT_NEAR(j["rmse_m"].get<double>(), 1.3, 1e-12);
  EXPECT_NEAR(j["x"]["rmse_m"].get<double>(), 0.3, 1e-12);
  EXPECT_NEAR(j["y"]["max_m"].get<double>(), 0.4, 1e-12);
  EXPECT_NEAR(j["z"]["min_m"].get<double>(), 1.2, 1e-12);
  EXPECT_EQ(j["matched"].get<int>(), 50);
  EXPECT_EQ(j["alignment"].get<std::string>(), "none");
  EXPECT_DOUBLE_EQ(j["scale"].get<double>(), 1.0);
  // The shape ptisim run writes: report["ate"]["sim3"]["rmse_m"].
  const nlohmann::json report = {{"ate", {{"sim3", j}}}};
  EXPECT_TRUE(report["ate"]["sim3"].contains("rmse_m"));
}

TEST(ToJson, FailedAteCarriesReasonNotStatistics) {
  const auto truth = testing::MakeOrbit(5);
  auto late = truth;
  for (StampedPose& p : late) p.t_ns += 60'000'000'000;
  const nlohmann::json j = ToJson(ComputeAte(late, truth, Alignment::kSim3));
  EXPECT_FALSE(j.contains("rmse_m"));
  EXPECT_EQ(j["matched"].get<int>(), 0);
  EXPECT_NE(j["failure"].get<std::string>().find("overlap"), std::string::npos);
}

TEST(FormatAteTable, ShowsOurRowsAndThePapersLabelled) {
  const std::string table = FormatAteTable(OffsetAte());
  for (const char* part : {"RMSE", "Median", "S.D.", "ours x", "ours resultant", "1.3000",
                           "paper PTI-SLAM resultant", "0.1447", "paper PTI-SLAM z",
                           "0.0230", "paper GPS-alignment resultant", "Table 2"}) {
    EXPECT_NE(table.find(part), std::string::npos) << part << "\n" << table;
  }
  // Ours come before the paper's.
  EXPECT_LT(table.find("ours resultant"), table.find("paper PTI-SLAM x"));
}

TEST(FormatRpeTable, ShowsTranslationAndRotation) {
  const auto truth = testing::MakeOrbit(100);
  const std::string table =
      FormatRpeTable(ComputeRpe(truth, truth, 400'000'000, Alignment::kSim3));
  EXPECT_NE(table.find("translation (m)"), std::string::npos) << table;
  EXPECT_NE(table.find("rotation (deg)"), std::string::npos) << table;
  EXPECT_NE(table.find("0.400 s"), std::string::npos) << table;
}

TEST(PaperReference, TablesHoldThePublishedRows) {
  int pti_rows = 0;
  for (const paper::AteRow& r : paper::kTable2) {
    if (std::string(r.method) == "PTI-SLAM") ++pti_rows;
    EXPECT_LE(r.min_m, r.median_m);
    EXPECT_LE(r.median_m, r.max_m);
    EXPECT_LE(r.mean_m, r.rmse_m);
  }
  EXPECT_EQ(pti_rows, 4);
  EXPECT_EQ(std::size(paper::kTable7), 12u);
  EXPECT_EQ(paper::kTable7[9].successes, 10);  // PTI-SLAM, normal
  EXPECT_DOUBLE_EQ(paper::kTable7[9].ate_rmse_m, 0.1279);
  EXPECT_DOUBLE_EQ(paper::kFailureAteRmseM, 0.8);
}

TEST(ToJson, VerdictFields) {
  RunVerdict v;
  v.success = true;
  v.reason = "ok";
  v.ate_threshold_m = 0.8;
  const nlohmann::json j = ToJson(v);
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_DOUBLE_EQ(j["ate_threshold_m"].get<double>(), 0.8);
}

}  // namespace
}  // namespace ptisim::slam
