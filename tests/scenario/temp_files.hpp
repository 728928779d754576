// Scenario files written by a test, in the test's own temporary folder; removed afterwards.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "temp_dir.hpp"

namespace coop::sim::testing {

class TempFiles {
 public:
  /// Writes `text` to `name` in the folder; returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    const auto path = dir_ / name;
    std::filesystem::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path.string();
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

 private:
  test_support::TempDir dir_;
};

}  // namespace coop::sim::testing
