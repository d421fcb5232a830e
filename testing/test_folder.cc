#include "testing/test_folder.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <system_error>

namespace oic {

namespace fs = std::filesystem;

std::vector<uint8_t> ReadFileBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

std::string ReadFileText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TestFolder::TestFolder() {
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  // Parameterized suites and tests have a '/' in their names.
  std::string name = "oic_" + std::to_string(::getpid()) + "_" + test->test_suite_name() + "_" + test->name();
  std::replace(name.begin(), name.end(), '/', '_');
  dir_ = fs::temp_directory_path() / name;
  fs::remove_all(dir_);
  fs::create_directories(dir_);
}

TestFolder::~TestFolder() {
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

std::string TestFolder::Write(const fs::path& name, const std::vector<uint8_t>& bytes) const {
  const fs::path path = dir_ / name;
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  EXPECT_TRUE(out.good()) << path;
  return path.string();
}

std::string TestFolder::Write(const fs::path& name, std::string_view text) const {
  const std::vector<uint8_t> bytes = Bytes(text);
  return Write(name, bytes);
}

}  // namespace oic
