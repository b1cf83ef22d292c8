#include "headway/survey/sheet.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace headway::survey {

std::string ProfileSheetSvg(const ProfileResult& result, const DesignOutline& outline,
                            const SheetOptions& o) {
  const core::CrossSection& cs = outline.section();
  const int n = static_cast<int>(result.sections.size());
  const int columns = std::max(1, o.columns);
  const int rows = std::max(1, (n + columns - 1) / columns);
  const int px = o.panel_px, legend = 40;
  const double margin = 0.8;  // metres around the design in a panel
  const double scale = (px - 30) / std::max(cs.width + 2 * margin, cs.height + 2 * margin);
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" "
      "font-family=\"sans-serif\" font-size=\"10\">\n<rect width=\"100%\" height=\"100%\" "
      "fill=\"white\"/>\n",
      columns * px, rows * px + legend);
  // Legend: the colour ramp from under- to over-break.
  for (int i = 0; i <= 20; ++i) {
    const double d = (i - 10) / 10.0 * o.colour_scale;
    const auto c = DeviationColour(d, o.colour_scale, 1e9);
    svg +=
        fmt::format("<rect x=\"{}\" y=\"8\" width=\"12\" height=\"12\" fill=\"rgb({},{},{})\"/>\n",
                    10 + 12 * i, c[0], c[1], c[2]);
  }
  svg += fmt::format(
      "<text x=\"10\" y=\"33\">under-break {:.2f} m</text><text x=\"150\" y=\"33\">over-break "
      "{:.2f} m</text><text x=\"280\" y=\"18\">design (black), measured outline (grey); "
      "angles from the crown, clockwise looking along increasing chainage</text>\n",
      -o.colour_scale, o.colour_scale);
  for (int k = 0; k < n; ++k) {
    const Section& s = result.sections[static_cast<std::size_t>(k)];
    const double x0 = (k % columns) * px, y0 = legend + (k / columns) * px;
    // Section (across, up) to panel pixels: up is up, the design centred.
    auto X = [&](double across) { return x0 + px / 2.0 + across * scale; };
    auto Y = [&](double up) { return y0 + px - 12 - (up + margin) * scale; };
    svg += fmt::format(
        "<g><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" "
        "stroke=\"#ccc\"/>\n",
        x0, y0, px, px);
    svg += fmt::format(
        "<text x=\"{:.0f}\" y=\"{:.0f}\">{:.2f} m  +{:.2f} / -{:.2f} m  {:.0f}%</text>\n", x0 + 4,
        y0 + 12, s.chainage, s.max_overbreak, s.max_underbreak, 100.0 * s.coverage);
    std::string design = "<polyline fill=\"none\" stroke=\"black\" stroke-width=\"1\" points=\"";
    for (double a = 0.0; a <= outline.Length() + 1e-9; a += 0.05) {
      const Eigen::Vector2d p = outline.PointAt(a);
      design += fmt::format("{:.1f},{:.1f} ", X(p.x()), Y(p.y()));
    }
    svg += design + "\"/>\n";
    const std::size_t every =
        std::max<std::size_t>(1, (s.samples.size() + static_cast<std::size_t>(o.max_points) - 1) /
                                     static_cast<std::size_t>(std::max(1, o.max_points)));
    for (std::size_t i = 0; i < s.samples.size(); i += every) {
      const SectionPoint& p = s.samples[i];
      const auto c = DeviationColour(p.kept ? p.distance : 1e9, o.colour_scale, 1e8);
      svg += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"1.2\" fill=\"rgb({},{},{})\"/>\n",
                         X(p.across), Y(p.up), c[0], c[1], c[2]);
    }
    // The measured outline: each observed bin's surface, a short stroke along the design.
    const double bin_length = outline.Length() / static_cast<double>(s.bin_distance.size());
    std::string measured;
    for (std::size_t b = 0; b < s.bin_distance.size(); ++b) {
      const double d = s.bin_distance[b];
      if (std::isnan(d)) continue;
      const double a0 = b * bin_length, a1 = (b + 1) * bin_length;
      const Eigen::Vector2d p0 = outline.PointAt(a0) + d * outline.NormalAt(0.5 * (a0 + a1));
      const Eigen::Vector2d p1 = outline.PointAt(a1) + d * outline.NormalAt(0.5 * (a0 + a1));
      measured +=
          fmt::format("M{:.1f},{:.1f}L{:.1f},{:.1f}", X(p0.x()), Y(p0.y()), X(p1.x()), Y(p1.y()));
    }
    if (!measured.empty()) {
      svg += "<path fill=\"none\" stroke=\"#555\" stroke-width=\"1.5\" d=\"" + measured + "\"/>\n";
    }
    svg += "</g>\n";
  }
  return svg + "</svg>\n";
}

}  // namespace headway::survey
