#pragma once
// Pictures of a roadway survey (BGR images; io encodes them): the over- and under-break along
// the chainage, and section panels (design outline, points coloured by signed distance, the
// measured outline) of chosen sections.

#include <opencv2/core.hpp>
#include <vector>

#include "headway/survey/profile.hpp"

namespace headway::render {

// Max over-break above the axis (red), max under-break below it (blue), the tolerance band
// (grey), and each section's coverage as a bar along the bottom; metres against chainage.
cv::Mat RenderChainagePlot(const survey::ProfileResult& result, double tolerance);

// One panel per section index in `which` (its samples needed), `columns` a row.
cv::Mat RenderSectionPanels(const survey::ProfileResult& result,
                            const survey::DesignOutline& outline,
                            const std::vector<std::size_t>& which, int columns = 3);

}  // namespace headway::render
