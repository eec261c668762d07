#pragma once
// Test helper: a temporary folder to write tiny world files into (deleted at the end).
#include <stb_image_write.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace ceilsim::test {

class WorldFiles {
 public:
  WorldFiles() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("ceilsim_world_" + std::string(info->test_suite_name()) + "_" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~WorldFiles() { std::filesystem::remove_all(dir_); }
  WorldFiles(const WorldFiles&) = delete;
  WorldFiles& operator=(const WorldFiles&) = delete;

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  // Writes text; returns the full path.
  std::string Text(const std::string& name, const std::string& text) const {
    std::filesystem::create_directories((dir_ / name).parent_path());
    std::ofstream(Path(name), std::ios::binary) << text;
    return Path(name);
  }
  // Writes an 8-bit gray PNG; rows[0] is the TOP row. '#' = 255, '.' = 0.
  void Png(const std::string& name, const std::vector<std::string>& rows) const {
    std::vector<std::vector<int>> gray;
    for (const std::string& r : rows) {
      gray.emplace_back();
      for (char c : r) gray.back().push_back(c == '#' ? 255 : 0);
    }
    Gray(name, gray);
  }
  void Gray(const std::string& name, const std::vector<std::vector<int>>& rows) const {
    const int h = int(rows.size()), w = int(rows[0].size());
    std::vector<unsigned char> px;
    for (const auto& r : rows)
      for (int v : r) px.push_back((unsigned char)v);
    std::filesystem::create_directories((dir_ / name).parent_path());
    ASSERT_NE(stbi_write_png(Path(name).c_str(), w, h, 1, px.data(), w), 0);
  }

 private:
  std::filesystem::path dir_;
};

}  // namespace ceilsim::test
