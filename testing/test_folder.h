// Tests only: a fresh folder for the files one test writes, removed afterwards.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace oic {

// Whole-file reading, for files a test wrote or a tool left behind: empty when the file cannot be read.
std::vector<uint8_t> ReadFileBytes(const std::filesystem::path& path);
std::string ReadFileText(const std::filesystem::path& path);

// Named by the process, the suite and the test (tests run in parallel, and some suites in two binaries), so
// it is constructed inside a running test. Names are relative to the folder; an absolute path stays itself.
class TestFolder {
 public:
  TestFolder();
  ~TestFolder();
  TestFolder(const TestFolder&) = delete;
  TestFolder& operator=(const TestFolder&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  std::string Path(const std::filesystem::path& name) const { return (dir_ / name).string(); }
  // Writes the file (its folders too) and returns its path.
  std::string Write(const std::filesystem::path& name, const std::vector<uint8_t>& bytes) const;
  std::string Write(const std::filesystem::path& name, std::string_view text) const;
  std::vector<uint8_t> ReadBytes(const std::filesystem::path& name) const {
    return ReadFileBytes(dir_ / name);
  }
  std::string ReadText(const std::filesystem::path& name) const { return ReadFileText(dir_ / name); }
  static std::vector<uint8_t> Bytes(std::string_view text) { return {text.begin(), text.end()}; }

 private:
  std::filesystem::path dir_;
};

// The fixture form: TEST_F(SomeTest, ...) with `class SomeTest : public TestFolderTest {}`.
class TestFolderTest : public ::testing::Test, public TestFolder {};

}  // namespace oic
