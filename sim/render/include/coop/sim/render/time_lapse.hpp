// Products of a trial for people: a time-lapse picture and a video of the Observer's view.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace coop::sim::render {

struct TimeLapseOptions {
  /// A pixel belongs to a moving object when |ΔB| + |ΔG| + |ΔR| against the background exceeds
  /// this (0–765 scale; sensor noise of SD 2 stays far below it).
  double threshold = 40.0;
  /// Opacity of the first frame's moving objects; it rises linearly to 1 for the last frame, so
  /// the final pose is solid and earlier ones are ghosts fading into the past.
  double first_alpha = 0.3;
  /// Frames kept; beyond it every other frame is dropped (intervals stay regular, doubled).
  int max_frames = 40;
  /// Writes each exposure's simulated time beside its moving objects and a small key in the
  /// top-left corner, for frames added with a time (thesis Fig. 33 has neither; a reader needs
  /// both).
  bool stamps = true;
};

/// The thesis's Figure 33 style picture: frames taken at regular intervals, each frame's moving
/// objects (found against a background) blended onto the background in time order.
class TimeLapse {
 public:
  explicit TimeLapse(const TimeLapseOptions& options = {});
  /// The scene without its moving objects (e.g. SceneRenderer::render_overhead with draw_box and
  /// draw_robots off). Without one, the per-pixel median of the frames is used. With one, only
  /// each frame's moving objects are kept (a crop), not the whole frame. Call before add();
  /// throws std::logic_error after it.
  void set_background(const cv::Mat& bgr);
  /// Adds a BGR 8UC3 frame (all frames and the background must have the same size) taken at
  /// simulated time `time_s` (NaN: unknown, no stamp).
  void add(const cv::Mat& bgr, double time_s = std::numeric_limits<double>::quiet_NaN());
  int frame_count() const { return static_cast<int>(frames_.size()); }
  /// Bytes of frame pixels held (crops with a background, whole frames without).
  std::size_t kept_bytes() const;
  /// The composite, BGR 8UC3. Throws std::logic_error with no frames.
  cv::Mat compose() const;
  /// compose() written as PNG; throws std::runtime_error if it cannot be written.
  void write_png(const std::string& path) const;

 private:
  /// A frame's moving objects: the pixels inside `rect` and which of them moved. Without a
  /// background yet, the whole frame and an empty mask (found at compose()).
  struct Kept {
    cv::Mat pixels;
    cv::Mat mask;
    cv::Rect rect;
    double time_s;
  };
  cv::Mat moving_mask(const cv::Mat& frame, const cv::Mat& background) const;
  Kept keep(const cv::Mat& frame, double time_s) const;
  void draw_stamps(cv::Mat& out, const cv::Mat& background) const;
  cv::Mat median_background() const;
  TimeLapseOptions options_;
  cv::Mat background_;
  std::vector<Kept> frames_;
  int stride_ = 1;  // keep every stride_-th added frame
  int added_ = 0;
  cv::Size size_;  // of the first frame
};

/// Writes `image` with cv::imwrite (the format from the extension); false if it cannot. Loads
/// the media module on first use (imgcodecs is not linked into programs); throws
/// std::runtime_error if the module cannot be loaded.
bool write_image(const std::string& path, const cv::Mat& image);

/// Loads the media module now (write_image and VideoRecorder do on first use); throws
/// std::runtime_error naming the files tried. A trial that will write media calls it at its
/// start, so a missing module fails it before it runs, not after.
void load_media();

/// A video of BGR frames over cv::VideoWriter (in the media module, as write_image). "MJPG" in
/// an .avi needs no codec library (OpenCV's built-in Motion-JPEG writer is the fallback when
/// FFmpeg is unavailable).
class VideoRecorder {
 public:
  /// Throws std::runtime_error if the file cannot be opened.
  VideoRecorder(const std::string& path, double fps, cv::Size frame_size,
                const std::string& fourcc = "MJPG");
  ~VideoRecorder();
  VideoRecorder(const VideoRecorder&) = delete;
  VideoRecorder& operator=(const VideoRecorder&) = delete;
  /// Appends a BGR 8UC3 frame of the size given at construction (throws otherwise).
  void write(const cv::Mat& bgr);
  int frame_count() const { return frames_; }
  /// Finishes the file (also done by the destructor).
  void close();

 private:
  void* video_ = nullptr;  // the media module's writer; null once closed
  cv::Size size_;
  int frames_ = 0;
};

}  // namespace coop::sim::render
