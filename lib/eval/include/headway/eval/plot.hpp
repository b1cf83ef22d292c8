#pragma once
// The ATE plot, as evaluate_ate.py draws it: a top view (x, y of the ground-truth frame) with
// the ground truth, the aligned estimate and the error of each associated pair; metre axes,
// equal scale, a legend.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "headway/core/trajectory.hpp"
#include "headway/eval/ate.hpp"

namespace headway::eval {

struct PlotOptions {
  int width = 1000;   // pixels
  int height = 800;   // pixels
  std::string title;  // drawn above the plot when not empty
};

// An 8-bit BGR image (io::EncodePicture makes PNG bytes).
cv::Mat RenderAtePlot(const core::Trajectory& groundtruth, const core::Trajectory& estimate,
                      const AteResult& ate, const PlotOptions& options = {});

}  // namespace headway::eval
