#include "tests/fuzz/fuzz_util.h"

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "slam/core/text_file.h"

namespace ptisim::fuzz {
namespace {

namespace fs = std::filesystem;

const std::string kSep(1, kFileSeparator);

TEST(FuzzUtil, SplitFilesCutsAtSeparatorsUpToMaxParts) {
  EXPECT_EQ(SplitFiles("a" + kSep + "b" + kSep + kSep + "d", 9),
            (std::vector<std::string_view>{"a", "b", "", "d"}));
  // The last part keeps further separators: no input is lost.
  EXPECT_EQ(SplitFiles("a" + kSep + "b" + kSep + "c", 2),
            (std::vector<std::string_view>{"a", "b" + kSep + "c"}));
  EXPECT_EQ(SplitFiles("", 3), (std::vector<std::string_view>{""}));
}

TEST(FuzzUtil, JoinFilesIsTheInverseOfSplitFiles) {
  const std::vector<std::string> parts = {"x: 1\n", "", "t,p\n", ""};
  const std::string joined = JoinFiles(parts);  // the views below point into it
  const std::vector<std::string_view> split = SplitFiles(joined, parts.size());
  EXPECT_EQ(std::vector<std::string>(split.begin(), split.end()), parts);
}

TEST(FuzzUtil, WriteFileSetReplacesTheFolderAndSkipsEmptyParts) {
  const std::string dir = ScratchDir() + "/set";
  const std::vector<std::string> names = {"top.txt", "sub/inner.csv", "gone.yaml"};
  WriteFileSet(dir, names, JoinFiles({"old", "", "stale"}));
  ASSERT_TRUE(fs::exists(dir + "/gone.yaml"));
  WriteFileSet(dir, names, JoinFiles({"one", "two"}));
  EXPECT_EQ(slam::ReadTextFile(dir + "/top.txt"), "one");
  EXPECT_EQ(slam::ReadTextFile(dir + "/sub/inner.csv"), "two");
  EXPECT_FALSE(fs::exists(dir + "/gone.yaml"));  // missing part: no file
}

TEST(FuzzUtil, ScratchFileIsRewrittenInTheProcessFolder) {
  const std::string path = ScratchFile("input.bin", std::string("\0\1", 2));
  EXPECT_EQ(fs::path(path).parent_path(), fs::path(ScratchDir()));
  ScratchFile("input.bin", "z");
  EXPECT_EQ(slam::ReadTextFile(path), "z");
}

TEST(FuzzUtil, Fnv1a64MatchesTheReferenceValues) {
  // FNV-1a 64 test vectors (the offset basis for "", then "a").
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
}

}  // namespace
}  // namespace ptisim::fuzz
