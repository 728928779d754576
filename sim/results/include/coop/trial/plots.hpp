// The batch's pictures, drawn with OpenCV only: traced box-centroid paths over the arena
// (thesis Figs 30/32), robot paths (Fig 34), final-distance histogram (Fig 31).
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "coop/trial/record.hpp"

namespace coop::trial {

/// One trial's record with its trace (the trace may be empty if it could not be read).
struct PlotTrial {
  TrialRecord record;
  TrialTrace trace;
};

/// Ground-truth box-centroid paths of all trials over the arena (floor metres), start dots,
/// goals drawn as green squares, start box outlines.
cv::Mat plot_box_paths(const std::vector<PlotTrial>& trials, const std::string& title);

/// Robot paths of all trials (start dot, end cross) with the box's start outline and the goal.
cv::Mat plot_robot_paths(const std::vector<PlotTrial>& trials, const std::string& title);

/// A histogram of `values` with `bins` equal bins over [min, max] of the finite values.
cv::Mat plot_histogram(const std::vector<double>& values, int bins, const std::string& title,
                       const std::string& x_label);

/// The colour of trial `i` of `n` in the path plots (the report's per-trial legend uses it).
cv::Scalar trial_colour(std::size_t i, std::size_t n);

/// One line of a sweep plot: per point, mean, SD and success rate (NaN: nothing to draw).
struct SweepSeries {
  std::string name;
  std::vector<double> mean, sd, success_rate;
};

/// A metric against the swept value: one x position per point (labelled `points`), mean with
/// SD bars and the success rate written beside each, one colour per series (seed set).
cv::Mat plot_sweep(const std::vector<std::string>& points, const std::vector<SweepSeries>& series,
                   const std::string& title, const std::string& x_label,
                   const std::string& y_label);

/// Draws every plot for each scenario into `plots_dir` (created if missing); returns the paths.
/// Robot paths are drawn for scenarios whose robots are not docked at the start (Exp E style).
std::vector<std::string> write_plots(const std::vector<PlotTrial>& trials,
                                     const std::string& plots_dir);

}  // namespace coop::trial
