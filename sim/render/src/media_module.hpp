// Internal: the image and video writers, in a module of their own (coop_media.so).
//
// OpenCV's imgcodecs and videoio bring GDAL, FFmpeg and GStreamer: ~55 MB resident and ~0.25 s
// of start-up in every process that links them. Only a trial asked for media (a time-lapse, an
// overlay picture, a video) needs them, so the module that links them is loaded with dlopen on
// the first write, and everything else (projected trials, the batch parent) never maps them.
#pragma once

#include <opencv2/core.hpp>

namespace coop::sim::render {

/// The module's functions (one build: the module and its loader are compiled together).
struct MediaModule {
  /// cv::imwrite: the format from the file name's extension; false if it cannot be written.
  bool (*write_image)(const char* path, const cv::Mat& image);
  /// A BGR video of `fourcc` (4 characters); null if it cannot be opened.
  void* (*open_video)(const char* path, const char* fourcc, double fps, cv::Size size);
  void (*write_video)(void* video, const cv::Mat& bgr);
  /// Finishes the file and frees `video`.
  void (*close_video)(void* video);
};

/// The module's entry point, `extern "C"` so dlsym finds it by this name.
#define COOP_MEDIA_ENTRY coop_media_module_v1

/// Loads the module (once per process) and returns its functions. Throws std::runtime_error
/// naming every file tried. Looked for at $COOP_MEDIA_MODULE; beside an installed program
/// (PREFIX/bin → PREFIX/lib…/coop/); in this build's tree; at the configured install prefix.
const MediaModule& media_module();

}  // namespace coop::sim::render
