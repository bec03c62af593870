#include "tools/ptisim/sweep.h"

#include <unistd.h>

#include <filesystem>

#include <gtest/gtest.h>

#include "slam/core/error.h"
#include "slam/core/text_file.h"
#include "tests/testing/expect_input_error.h"

namespace ptisim::tools {
namespace {
namespace fs = std::filesystem;

TEST(ExpandList, ListsRangesAndStepsMix) {
  EXPECT_EQ(ExpandList("6,8,10..15..5", "--set"),
            (std::vector<std::string>{"6", "8", "10", "15"}));
  EXPECT_EQ(ExpandList("1..4", "--set"), (std::vector<std::string>{"1", "2", "3", "4"}));
  // Counted from lo, so the last value is hi exactly.
  const std::vector<std::string> tenths = ExpandList("0..1..0.1", "--set");
  ASSERT_EQ(tenths.size(), 11u);
  EXPECT_EQ(tenths[3], "0.3");
  EXPECT_EQ(tenths.back(), "1");
  EXPECT_EQ(ExpandList("normal,against_sun", "--lighting"),
            (std::vector<std::string>{"normal", "against_sun"}));
}

TEST(ExpandList, RejectsEmptyItemsAndBadRanges) {
  EXPECT_THROW(ExpandList("6,,8", "--set"), slam::InputError);
  EXPECT_THROW(ExpandList("8..6", "--set"), slam::InputError);
  EXPECT_THROW(ExpandList("1..x", "--set"), slam::InputError);
  EXPECT_THROW(ExpandList("1..5..0", "--set"), slam::InputError);
  EXPECT_THROW(ExpandList("1..2..3..4", "--set"), slam::InputError);
  try {
    ExpandList("1..x", "--set slam.semantic.window");
    FAIL();
  } catch (const slam::InputError& e) {
    EXPECT_EQ(e.where().file, "--set slam.semantic.window");
    EXPECT_NE(std::string(e.what()).find("'x' is not a number"), std::string::npos);
  }
}

TEST(SetAxis, SweepsOneKeyAndNeedsAnEqualsSign) {
  const SweepAxis axis = SetAxis("slam.semantic.window=6,10");
  EXPECT_EQ(axis.name, "slam.semantic.window");
  ASSERT_EQ(axis.values.size(), 2u);
  EXPECT_EQ(axis.values[1].label, "10");
  EXPECT_EQ(axis.values[1].args,
            (std::vector<std::string>{"--set", "slam.semantic.window=10"}));
  EXPECT_THROW(SetAxis("slam.semantic.window"), slam::InputError);
  EXPECT_THROW(SetAxis("=6"), slam::InputError);
}

TEST(ScenarioAxis, NamesThePlanAndLightingOfEachScenario) {
  const SweepAxis axis = ScenarioAxis("rapid_rotation,light_change");
  ASSERT_EQ(axis.values.size(), 2u);
  EXPECT_EQ(axis.values[0].args,
            (std::vector<std::string>{"--plan", "flightplans/rapid_rotation.yaml",
                                      "--lighting", "scenes/lighting/normal.yaml"}));
  EXPECT_EQ(axis.values[1].args[3], "scenes/lighting/light_change.yaml");
  EXPECT_THROW(ScenarioAxis("fog"), slam::InputError);
}

TEST(ParseSeeds, ACountOrAList) {
  EXPECT_EQ(ParseSeeds("3"), (std::vector<uint64_t>{1, 2, 3}));
  EXPECT_EQ(ParseSeeds("4,9..11"), (std::vector<uint64_t>{4, 9, 10, 11}));
  EXPECT_EQ(ParseSeeds("7..7"), (std::vector<uint64_t>{7}));
  EXPECT_THROW(ParseSeeds("0"), slam::InputError);
  EXPECT_THROW(ParseSeeds("two"), slam::InputError);
  EXPECT_THROW(ParseSeeds(""), slam::InputError);
  EXPECT_THROW(ParseSeeds("-1"), slam::InputError);
  EXPECT_EQ(ParseSeeds(std::to_string(kMaxSweepJobs)).size(), kMaxSweepJobs);
  EXPECT_THROW(ParseSeeds(std::to_string(kMaxSweepJobs + 1)), slam::InputError);
  EXPECT_THROW(ParseSeeds("1000000000"), slam::InputError);  // was bad_alloc
}

TEST(ExpandSweep, RefusesMoreJobsThanTheLimitBeforeExpanding) {
  const SweepAxis axis = SetAxis("slam.semantic.window=1..101");
  const std::vector<uint64_t> seeds = ParseSeeds("100");  // 101 x 100 jobs
  testing::ExpectInputError([&] { ExpandSweep({axis}, seeds, {}); },
                            {"10100 jobs", "at most 10000"});
  EXPECT_EQ(ExpandSweep({axis}, ParseSeeds("99"), {}).size(), 101u * 99u);
}

TEST(ExpandSweep, IsTheProductOfTheAxesWithTheSeedInnermost) {
  const std::vector<SweepJob> jobs = ExpandSweep(
      {SetAxis("slam.semantic.window=6,10"), LightingAxis("normal,against_sun")}, {1, 2},
      {"--size", "320x240"});
  ASSERT_EQ(jobs.size(), 8u);
  EXPECT_EQ(jobs[0].name, "job_0001");
  EXPECT_EQ(jobs[7].name, "job_0008");
  EXPECT_EQ(jobs[0].cell, "slam.semantic.window=6 lighting=normal");
  EXPECT_EQ(jobs[1].cell, jobs[0].cell);
  EXPECT_EQ(jobs[1].seed, 2u);
  EXPECT_EQ(jobs[2].cell, "slam.semantic.window=6 lighting=against_sun");
  EXPECT_EQ(jobs[7].cell, "slam.semantic.window=10 lighting=against_sun");
  EXPECT_EQ(jobs[3].args,
            (std::vector<std::string>{
                "--size", "320x240", "--set", "slam.semantic.window=6", "--lighting",
                "scenes/lighting/against_sun.yaml", "--seed", "2"}));
  // No axes: one cell of seeds.
  const std::vector<SweepJob> seeds_only = ExpandSweep({}, {5, 6}, {});
  ASSERT_EQ(seeds_only.size(), 2u);
  EXPECT_EQ(seeds_only[1].cell, "all");
}

TEST(ShellQuote, QuotesOnlyWhatTheShellWouldSplit) {
  EXPECT_EQ(ShellQuote("slam.semantic.window=6"), "slam.semantic.window=6");
  EXPECT_EQ(ShellQuote("/tmp/a b"), "'/tmp/a b'");
  EXPECT_EQ(ShellQuote("it's"), "'it'\\''s'");
  EXPECT_EQ(ShellQuote(""), "''");
}

TEST(JobCommand, RunsPtisimIntoTheJobsOwnFolderAndLog) {
  const std::vector<SweepJob> jobs = ExpandSweep({}, {3}, {"--frames", "10"});
  EXPECT_EQ(JobCommand("/opt/ptisim", jobs[0], "/data/sw"),
            "/opt/ptisim run --frames 10 --seed 3 --out /data/sw/runs/job_0001 > "
            "/data/sw/logs/job_0001.log 2>&1");
}

TEST(RecommendWindow, TakesTheLargestWindowWhoseBatchFitsTheKeyframePeriod) {
  const WindowRecommendation r =
      RecommendWindow({{15, 900, 0.8}, {6, 500, 0.8}, {10, 700, 0.8}, {12, 790, 0.8}});
  EXPECT_TRUE(r.found);
  EXPECT_EQ(r.window, 12);
  EXPECT_NE(r.reason.find("N = 15: batch 900.0 ms > keyframe period 800 ms"),
            std::string::npos);
  // A larger window that fits in its own (longer) period counts.
  EXPECT_EQ(RecommendWindow({{6, 500, 0.6}, {8, 650, 0.7}}).window, 8);
  const WindowRecommendation none = RecommendWindow({{6, 500, 0.4}});
  EXPECT_FALSE(none.found);
  EXPECT_NE(none.reason.find("no window"), std::string::npos);
}

// A sweep folder as jobs leave it: a manifest and some reports.
class MergeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        (fs::temp_directory_path() / ("ptisim_merge_test_" + std::to_string(::getpid())))
            .string();
    fs::remove_all(dir_);
    const std::vector<SweepJob> jobs =
        ExpandSweep({SetAxis("slam.semantic.window=6,10")}, {1, 2}, {});
    std::vector<std::string> commands;
    for (const SweepJob& j : jobs) commands.push_back(JobCommand("ptisim", j, dir_));
    fs::create_directories(dir_ + "/runs");
    slam::WriteTextFile(dir_ + "/sweep.json",
                        SweepManifest(jobs, commands, "sweep").dump() + "\n");
  }
  void TearDown() override { fs::remove_all(dir_); }

  void WriteReport(const std::string& job, const std::string& text) {
    fs::create_directories(dir_ + "/runs/" + job);
    slam::WriteTextFile(dir_ + "/runs/" + job + "/report.json", text);
  }

  // What every run report holds, whatever else it says.
  static nlohmann::json RunReport() {
    return {{"configuration", nlohmann::json::object()}, {"tracking", {{"frames", 100}}}};
  }

  static std::string Report(bool success, double ate, double batch_ms, bool right) {
    nlohmann::json r = RunReport();
    r["success"]["success"] = success;
    r["ate"]["sim3"]["rmse_m"] = ate;
    r["objects"] = {{"truth_visible", 7}, {"mapped_visible", 7}, {"duplicates", 0},
                    {"ghosts", 0},        {"rmse_m", 0.05},      {"batch_period_s", 1.0}};
    r["geo"] = {{"association_correct", right}, {"rmse_m", 0.1}, {"max_m", 0.2}};
    r["timing"]["semantic_batch_ms"]["median"] = batch_ms;
    return r.dump();
  }

  std::string dir_;
};

TEST_F(MergeTest, ListsMissingAndCorruptJobsAndMergesTheRest) {
  WriteReport("job_0001", Report(true, 0.01, 100, true));
  nlohmann::json failed = nlohmann::json::parse(Report(false, 0.90, 120, false));
  failed["success"]["reason"] = "ATE RMSE 0.9000 m exceeds the limit 0.6000 m";
  failed["success"]["failure_t_s"] = 12.5;
  failed["success"]["light"] = {{"t_s", 12.5},
                                {"sun_angle_deg", 20.0},
                                {"conditions", {"sun 14 deg from the optical axis"}}};
  WriteReport("job_0002", failed.dump());
  WriteReport("job_0003", "{ not json");
  // job_0004 never ran.
  const MergeInput input = ReadResults({dir_});
  ASSERT_EQ(input.results.size(), 2u);
  ASSERT_EQ(input.problems.size(), 2u);
  EXPECT_NE(input.problems[0].find("job_0003: corrupt"), std::string::npos);
  EXPECT_NE(input.problems[1].find("job_0004: no report.json"), std::string::npos);

  const std::vector<CellSummary> cells = SummarizeCells(input.results);
  ASSERT_EQ(cells.size(), 1u);
  const CellSummary& c = cells[0];
  EXPECT_EQ(c.cell, "slam.semantic.window=6");
  EXPECT_EQ(c.runs, 2);
  EXPECT_EQ(c.slam_success, 1);
  EXPECT_DOUBLE_EQ(c.ate_rmse_m, 0.01);  // over the successes only
  EXPECT_EQ(c.failed_seeds, (std::vector<uint64_t>{2}));
  EXPECT_EQ(c.association_right, 1);
  EXPECT_EQ(c.all_mapped, 2);
  EXPECT_DOUBLE_EQ(c.batch_ms, 110.0);  // median of 100 and 120

  const std::string summary = FormatSummary(input, cells);
  EXPECT_NE(summary.find("| slam.semantic.window=6 | 2 | 1/2 | 1.00 |"),
            std::string::npos);
  EXPECT_NE(summary.find("not merged (2)"), std::string::npos);
  EXPECT_NE(summary.find("recommended window: N = 6"), std::string::npos);
  EXPECT_NE(summary.find("0.285 m, 521 / 488 / 33 ms"),
            std::string::npos);  // paper's N = 6
  // The failed run with its verdict and the light that broke it.
  EXPECT_NE(
      summary.find("- slam.semantic.window=6 seed 2: ATE RMSE 0.9000 m exceeds the "
                   "limit 0.6000 m; sun 14 deg from the optical axis (at t = 12.5 s"),
      std::string::npos)
      << summary;
  const nlohmann::json json = SummaryJson(input, cells);
  ASSERT_EQ(json["failures"].size(), 1u);
  EXPECT_EQ(json["failures"][0]["seed"], 2);
  EXPECT_EQ(json["failures"][0]["failure_t_s"], 12.5);
}

TEST_F(MergeTest, OddReportsDoNotStopTheMerge) {
  nlohmann::json odd = RunReport();
  odd["success"] = "no";
  WriteReport("job_0001", odd.dump());
  odd["success"] = {{"success", false}, {"reason", 7}};
  WriteReport("job_0002", odd.dump());
  odd = RunReport();
  odd["ate"] = {1, 2};
  odd["objects"] = "many";
  WriteReport("job_0003", odd.dump());
  WriteReport("job_0004", Report(true, 0.01, 100, true));
  const MergeInput input = ReadResults({dir_});
  ASSERT_EQ(input.results.size(), 4u);
  const std::vector<CellSummary> cells = SummarizeCells(input.results);
  std::string summary;
  ASSERT_NO_THROW(summary = FormatSummary(input, cells));
  // Only the well-formed failure is listed, undated.
  EXPECT_NE(summary.find("seed 2: failed; failure not dated"), std::string::npos)
      << summary;
  nlohmann::json json;
  ASSERT_NO_THROW(json = SummaryJson(input, cells));
  EXPECT_EQ(json["failures"].size(), 1u);
  EXPECT_NO_THROW(ResultsCsv(input.results));
}

TEST_F(MergeTest, ReportsThatAreNotRunReportsAreListedNotCounted) {
  WriteReport("job_0001", "[1, 2]");
  WriteReport("job_0002", R"({"success": {"success": true}})");  // no configuration
  nlohmann::json no_frames = RunReport();
  no_frames["tracking"] = {{"frames", "many"}};
  WriteReport("job_0003", no_frames.dump());
  WriteReport("job_0004", Report(true, 0.01, 100, true));
  const MergeInput input = ReadResults({dir_});
  ASSERT_EQ(input.results.size(), 1u);
  ASSERT_EQ(input.problems.size(), 3u);
  // A run folder's configuration is read for its cell: its fields' types
  // are checked too (fuzzing: a list as the seed threw nlohmann's type_error).
  nlohmann::json odd_seed = nlohmann::json::parse(Report(true, 0.01, 100, true));
  odd_seed["configuration"]["seed"] = {"x"};
  WriteReport("job_0002", odd_seed.dump());
  testing::ExpectInputError([&] { ReadResults({dir_ + "/runs/job_0002"}); },
                            {"configuration.seed is not a whole number"});
  EXPECT_NE(input.problems[0].find("job_0001: "), std::string::npos);
  EXPECT_NE(input.problems[0].find("not a ptisim run report (not a JSON object)"),
            std::string::npos);
  EXPECT_NE(input.problems[1].find("no configuration object"), std::string::npos);
  EXPECT_NE(input.problems[2].find("no tracking.frames count"), std::string::npos);
  // A run folder named on the command line is refused by name.
  testing::ExpectInputError([&] { ReadResults({dir_ + "/runs/job_0001"}); },
                            {"job_0001", "not a ptisim run report"});
  EXPECT_NO_THROW(ReadResults({dir_ + "/runs/job_0004"}));
}

TEST_F(MergeTest, TheSameRunsNamedTwiceAreRefused) {
  WriteReport("job_0001", Report(true, 0.01, 100, true));
  testing::ExpectInputError([&] { ReadResults({dir_, dir_ + "/"}); }, {"the same runs"});
  testing::ExpectInputError(
      [&] {
        ReadResults({dir_, dir_ + "/runs/job_0001"});
      },
      {"job_0001", "the same runs as " + dir_});
  testing::ExpectInputError(
      [&] {
        ReadResults({dir_ + "/runs/job_0001", dir_});
      },
      {"the same runs"});
  testing::ExpectInputError(
      [&] {
        ReadResults({dir_ + "/runs/job_0001", dir_ + "/runs/../runs/job_0001"});
      },
      {"the same runs"});
}

TEST_F(MergeTest, AFolderThatIsNeitherASweepNorARunIsBadInput) {
  EXPECT_THROW(ReadResults({dir_ + "/runs"}), slam::InputError);
  slam::WriteTextFile(dir_ + "/sweep.json", "{\"jobs\": 3}");
  EXPECT_THROW(ReadResults({dir_}), slam::InputError);
}

}  // namespace
}  // namespace ptisim::tools
