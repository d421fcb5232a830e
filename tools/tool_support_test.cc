#include "tools/tool_support.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "testing/test_folder.h"

namespace oic {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(StagedOutput, CommitReplacesTheTargetAndDroppingLeavesNothing) {
  const TestFolder folder;
  const fs::path& dir = folder.dir();
  const std::string target = (dir / "out.ply").string();
  std::ofstream(target) << "old";
  const std::vector<uint8_t> a = {'n', 'e'}, b = {'w'};
  {
    auto output = StagedOutput::Create(target);
    ASSERT_TRUE(output.ok()) << output.status().ToString();
    ASSERT_TRUE(output->Write(a).ok());
    EXPECT_EQ(ReadFileText(target), "old");  // nothing shows before the commit
    EXPECT_EQ(Entries(dir).size(), 2u);
    ASSERT_TRUE(output->Write(b).ok());
    ASSERT_TRUE(output->Commit().ok());
  }
  EXPECT_EQ(ReadFileText(target), "new");
  EXPECT_EQ(Entries(dir), std::vector<std::string>{"out.ply"});
  {
    auto dropped = StagedOutput::Create(target);
    ASSERT_TRUE(dropped.ok());
    ASSERT_TRUE(dropped->Write(a).ok());
    StagedOutput moved = std::move(dropped).value();  // a move hands the file on; only one removes it
  }
  EXPECT_EQ(ReadFileText(target), "new");
  EXPECT_EQ(Entries(dir), std::vector<std::string>{"out.ply"});
  const auto missing = StagedOutput::Create((dir / "no" / "x.ply").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("cannot create a temporary file beside"), std::string::npos);
  fs::remove_all(dir);
}

TEST(ToolSupport, OutputNamesAndExtensions) {
  EXPECT_EQ(LowerExtension("a/b.c/X.PLY"), ".ply");
  EXPECT_EQ(LowerExtension("a.b/x"), "");
  EXPECT_TRUE(CheckOutputName("-o", "x.Ply", {".ply"}, "PLY").ok());
  EXPECT_TRUE(CheckOutputName("-o", "x", {".ply"}, "PLY").ok());
  EXPECT_TRUE(CheckOutputName("-o", "-", {".ply"}, "PLY").ok());
  const Status bad = CheckOutputName("-o", "x.obj", {".ply", ".txt"}, "writes PLY");
  EXPECT_EQ(bad.message(), "-o 'x.obj': writes PLY; expected a name ending in .ply or .txt");
}

}  // namespace
}  // namespace oic
