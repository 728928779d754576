#include "coop/observer/config_io.hpp"

#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>

namespace coop::observer {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& key, const std::string& what) {
  throw std::runtime_error(path + ": key '" + key + "': " + what);
}

HsvRange read_range(const cv::FileNode& node, const std::string& path, const std::string& key) {
  if (!node.isSeq() || node.size() != 6)
    fail(path, key, "needs [h_min, h_max, s_min, s_max, v_min, v_max]");
  int v[6];
  for (int i = 0; i < 6; ++i) {
    if (!node[i].isInt()) fail(path, key, "values must be integers");
    v[i] = static_cast<int>(node[i]);
  }
  return HsvRange{v[0], v[1], v[2], v[3], v[4], v[5]};
}

void write_range(cv::FileStorage& fs, const std::string& key, const HsvRange& r) {
  fs << key << "[:" << r.h_min << r.h_max << r.s_min << r.s_max << r.v_min << r.v_max << "]";
}

}  // namespace

ObserverConfig load_observer_config(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": not a YAML/JSON config: " + e.what());
  }
  if (!fs.isOpened()) throw std::runtime_error(path + ": cannot open");
  ObserverConfig c;
  if (!fs["red"].empty()) c.red = read_range(fs["red"], path, "red");
  if (!fs["green"].empty()) c.green = read_range(fs["green"], path, "green");
  if (!fs["min_blob_area_px"].empty()) {
    if (!fs["min_blob_area_px"].isReal() && !fs["min_blob_area_px"].isInt())
      fail(path, "min_blob_area_px", "needs a number");
    c.min_blob_area_px = static_cast<double>(fs["min_blob_area_px"]);
  }
  const cv::FileNode robots = fs["robots"];
  if (!robots.empty()) {
    if (!robots.isSeq()) fail(path, "robots", "needs a list of {id, hsv}");
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const std::string key = "robots[" + std::to_string(i) + "]";
      const cv::FileNode r = robots[static_cast<int>(i)];
      if (!r["id"].isInt()) fail(path, key + ".id", "needs an integer");
      c.robot_colours.emplace_back(static_cast<int>(r["id"]),
                                   read_range(r["hsv"], path, key + ".hsv"));
    }
  }
  return c;
}

void save_observer_config(const ObserverConfig& c, const std::string& path) {
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw std::runtime_error(path + ": cannot open for writing");
  write_range(fs, "red", c.red);
  write_range(fs, "green", c.green);
  fs << "min_blob_area_px" << c.min_blob_area_px;
  fs << "robots"
     << "[";
  for (const auto& [id, range] : c.robot_colours) {
    fs << "{"
       << "id" << id;
    write_range(fs, "hsv", range);
    fs << "}";
  }
  fs << "]";
}

}  // namespace coop::observer
