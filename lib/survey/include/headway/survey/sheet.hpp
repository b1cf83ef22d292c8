#pragma once
// The section sheet (profiles.svg): a panel a section, as tunnel survey reports draw them: the
// design outline, the measured points coloured by signed distance (DeviationColour), the measured
// outline, and the section's chainage and extreme over- and under-break.

#include <string>

#include "headway/survey/profile.hpp"

namespace headway::survey {

struct SheetOptions {
  int columns = 6;
  int panel_px = 220;         // a panel's width and height, pixels
  int max_points = 400;       // drawn per section (every n-th)
  double colour_scale = 0.3;  // metres of distance at full colour
};

std::string ProfileSheetSvg(const ProfileResult& result, const DesignOutline& outline,
                            const SheetOptions& options = {});

}  // namespace headway::survey
