#include "slam/core/output_dir.h"

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "slam/core/text_file.h"
#include "tests/testing/expect_input_error.h"

namespace ptisim::slam {
namespace {
namespace fs = std::filesystem;

class OutputDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ =
        fs::temp_directory_path() / ("ptisim_output_dir_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  std::string At(const std::string& name) const { return (root_ / name).string(); }
  // A folder as an earlier ptisim run left it.
  std::string PtisimOutput(const std::string& name) {
    StagedOutputDir out({At(name)});
    WriteTextFile(out.Path("result.txt"), "old\n");
    out.Commit();
    return At(name);
  }
  // The PID of a process that has exited (and been reaped).
  static pid_t GonePid() {
    const pid_t pid = ::fork();
    if (pid == 0) ::_exit(0);
    ::waitpid(pid, nullptr, 0);
    return pid;
  }

  fs::path root_;
};

TEST_F(OutputDirTest, CommitMovesTheStagedFolderInPlaceWithTheMarker) {
  const std::string out = At("run");
  {
    StagedOutputDir dir({out});
    WriteTextFile(dir.Path("a.txt"), "x\n");
    EXPECT_FALSE(fs::exists(out));
    dir.Commit();
  }
  EXPECT_TRUE(fs::exists(out + "/a.txt"));
  EXPECT_TRUE(fs::exists(out + "/" + kOutputMarker));
}

TEST_F(OutputDirTest, ForceReplacesOnlyWhatPtisimWrote) {
  const std::string ours = PtisimOutput("ours");
  testing::ExpectInputError([&] { StagedOutputDir dir({ours}); }, {"pass --force"});
  {
    StagedOutputDir dir({ours, true});
    dir.Commit();
  }
  EXPECT_FALSE(fs::exists(ours + "/result.txt"));  // replaced

  const std::string user = At("user");
  fs::create_directories(user);
  std::ofstream(user + "/keep.txt") << "mine\n";
  testing::ExpectInputError(
      [&] {
        StagedOutputDir dir({user, true});
      },
      {"user", "ptisim did not write this folder"});
  EXPECT_TRUE(fs::exists(user + "/keep.txt"));

  const std::string file = At("file.txt");
  std::ofstream(file) << "mine\n";
  testing::ExpectInputError(
      [&] {
        StagedOutputDir dir({file, true});
      },
      {"file.txt", "not a folder"});
  EXPECT_EQ(ReadTextFile(file), "mine\n");
}

TEST_F(OutputDirTest, ForceNeverReplacesAFolderHoldingAnInput) {
  const std::string seq = PtisimOutput("seq");
  std::ofstream(seq + "/scene.yaml") << "name: x\n";
  // The folder itself as the input (slam --sequence D --out D), a file in it
  // (render --scene D/s.yaml --out D), or the same folder by another path.
  for (const std::string& input :
       {seq, seq + "/scene.yaml", At("seq/../seq/scene.yaml")}) {
    testing::ExpectInputError(
        [&] {
          StagedOutputDir dir({seq, true, {input}});
        },
        {"an input of this command"});
  }
  EXPECT_TRUE(fs::exists(seq + "/result.txt"));
  // Inputs elsewhere (or built-in names that are no path) do not matter.
  EXPECT_NO_THROW(StagedOutputDir({seq, true, {At("other.yaml"), "segnet-paper"}}));
}

TEST_F(OutputDirTest, StagingLeftByAKilledRunIsRemoved) {
  const pid_t gone = GonePid();
  const std::string stale = At(".run.partial-" + std::to_string(gone));
  const std::string live = At(".run.partial-1");  // init: always running
  const std::string other = At(".other.partial-" + std::to_string(gone));
  for (const std::string& d : {stale, live, other}) fs::create_directories(d);
  {
    StagedOutputDir dir({At("run")});
    dir.Commit();
  }
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));   // its run may still be going
  EXPECT_TRUE(fs::exists(other));  // another output's
}

TEST_F(OutputDirTest, AnOldResultWhoseReplacementNeverArrivedComesBack) {
  // Killed between moving the old result aside and the new one in.
  const std::string run = PtisimOutput("run");
  const std::string aside = At(".run.old-" + std::to_string(GonePid()));
  fs::rename(run, aside);
  EXPECT_EQ(RemoveStaleStaging(run), 0);
  EXPECT_EQ(ReadTextFile(run + "/result.txt"), "old\n");
  EXPECT_FALSE(fs::exists(aside));
  // With the result in place, a leftover old copy is removed.
  fs::create_directories(aside);
  EXPECT_EQ(RemoveStaleStaging(run), 1);
  EXPECT_FALSE(fs::exists(aside));
}

TEST_F(OutputDirTest, CheckWritableFileGuardsFilesAndInputs) {
  const std::string file = At("out.csv");
  EXPECT_NO_THROW(CheckWritableFile({file}));
  std::ofstream(file) << "x\n";
  testing::ExpectInputError([&] { CheckWritableFile({file}); }, {"pass --force"});
  EXPECT_NO_THROW(CheckWritableFile({file, true}));
  testing::ExpectInputError(
      [&] {
        CheckWritableFile({file, true, {file}});
      },
      {"an input of this command"});
  testing::ExpectInputError(
      [&] {
        CheckWritableFile({root_.string(), true});
      },
      {"not a regular file"});
}

}  // namespace
}  // namespace ptisim::slam
