#include "headway/pipeline/survey.hpp"

#include <fmt/format.h>
#include <fmt/printf.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "headway/core/options.hpp"
#include "headway/io/atomic_file.hpp"
#include "headway/io/cloud_io.hpp"
#include "headway/io/error.hpp"
#include "headway/io/image_io.hpp"
#include "headway/io/manifest.hpp"
#include "headway/io/roadway_io.hpp"
#include "headway/io/survey_io.hpp"
#include "headway/io/trajectory_io.hpp"
#include "headway/pipeline/workspace.hpp"
#include "headway/render/profile_images.hpp"
#include "headway/survey/sheet.hpp"

namespace headway::pipeline {
namespace fs = std::filesystem;
namespace {

std::string PartKey(survey::OutlinePart part) {
  std::string s = survey::PartName(part);
  std::replace(s.begin(), s.end(), ' ', '_');
  return s;
}

std::string Number(double v, const char* format = "%.4f") {
  return std::isfinite(v) ? fmt::sprintf(format, v) : std::string();
}

std::string ProfilesCsv(const survey::ProfileResult& r) {
  std::string out =
      "chainage_m,design_area_m2,measured_area_m2,overbreak_area_m2,underbreak_area_m2,"
      "max_overbreak_m,max_underbreak_m,coverage,max_overbreak_part,max_overbreak_angle_deg,"
      "max_underbreak_part,max_underbreak_angle_deg,centre_offset_across_m,centre_offset_up_m,"
      "points,points_kept\n";
  for (const survey::Section& s : r.sections) {
    const bool over = s.max_overbreak > 0.0, under = s.max_underbreak > 0.0;
    out += fmt::sprintf(
        "%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.3f,%s,%s,%s,%s,%s,%s,%zu,%zu\n", s.chainage,
        s.design_area, s.measured_area, s.overbreak_area, s.underbreak_area, s.max_overbreak,
        s.max_underbreak, s.coverage, over ? PartKey(s.max_overbreak_at.part) : "",
        over ? Number(s.max_overbreak_at.angle_deg, "%.1f") : "",
        under ? PartKey(s.max_underbreak_at.part) : "",
        under ? Number(s.max_underbreak_at.angle_deg, "%.1f") : "", Number(s.centre_offset_across),
        Number(s.centre_offset_up), s.points, s.points_kept);
  }
  return out;
}

// Runs of consecutive sections beyond the tolerance, over- (sign +1) or under-break (-1).
std::string Runs(const survey::ProfileResult& r, double tolerance, double every, bool over) {
  std::string out;
  const auto& S = r.sections;
  for (std::size_t i = 0; i < S.size();) {
    auto beyond = [&](std::size_t k) {
      return (over ? S[k].max_overbreak : S[k].max_underbreak) > tolerance;
    };
    if (!beyond(i)) {
      ++i;
      continue;
    }
    std::size_t j = i;
    double worst = 0.0, volume = 0.0;
    const survey::Section* at = &S[i];
    while (j < S.size() && beyond(j) &&
           (j == i || S[j].chainage - S[j - 1].chainage < 1.5 * every)) {
      const double m = over ? S[j].max_overbreak : S[j].max_underbreak;
      if (m > worst) worst = m, at = &S[j];
      volume += (over ? S[j].overbreak_area : S[j].underbreak_area) * every;
      ++j;
    }
    const survey::OutlinePlace& place = over ? at->max_overbreak_at : at->max_underbreak_at;
    out += fmt::sprintf(
        "  - {from_m: %.2f, to_m: %.2f, sections: %zu, max_m: %.3f, at_chainage_m: %.2f, "
        "side: %s, angle_deg: %.0f, volume_m3: %.3f}\n",
        S[i].chainage, S[j - 1].chainage, j - i, worst, at->chainage, PartKey(place.part),
        place.angle_deg, volume);
    i = j;
  }
  return out.empty() ? " []\n" : "\n" + out;
}

std::string ProfilesSummary(const survey::ProfileResult& r, const survey::ProfileOptions& o,
                            const fs::path& design, const fs::path& cloud) {
  const survey::ProfileSummary& m = r.summary;
  std::string out = fmt::sprintf(
      "design: %s\ncloud: %s\ncloud_points: %zu\nsections: %zu\nevery_m: %.3f\nslice_m: %.3f\n",
      design.string(), cloud.string(), m.points, m.sections, o.every, o.slice);
  if (!r.sections.empty()) {
    out += fmt::sprintf("chainage_from_m: %.3f\nchainage_to_m: %.3f\n", r.sections.front().chainage,
                        r.sections.back().chainage);
  }
  std::size_t thin = 0;
  for (const auto& s : r.sections) thin += s.coverage < 0.5;
  out += fmt::sprintf(
      "mean_coverage: %.3f\nsections_below_half_coverage: %zu\ndesign_volume_m3: %.3f\n"
      "overbreak_volume_m3: %.4f\nunderbreak_volume_m3: %.4f\ntolerance_m: %.3f\n",
      m.mean_coverage, thin, m.design_volume, m.overbreak_volume, m.underbreak_volume, o.tolerance);
  out += "overbreak_runs:" + Runs(r, o.tolerance, o.every, true);
  out += "underbreak_runs:" + Runs(r, o.tolerance, o.every, false);
  // The five worst sections each way.
  for (const bool over : {true, false}) {
    std::vector<const survey::Section*> worst;
    for (const auto& s : r.sections) worst.push_back(&s);
    std::sort(worst.begin(), worst.end(), [&](const survey::Section* a, const survey::Section* b) {
      return over ? a->max_overbreak > b->max_overbreak : a->max_underbreak > b->max_underbreak;
    });
    worst.resize(std::min<std::size_t>(5, worst.size()));
    out += over ? "worst_overbreak:\n" : "worst_underbreak:\n";
    for (const survey::Section* s : worst) {
      const survey::OutlinePlace& p = over ? s->max_overbreak_at : s->max_underbreak_at;
      out += fmt::sprintf("  - {chainage_m: %.2f, max_m: %.3f, side: %s, angle_deg: %.0f}\n",
                          s->chainage, over ? s->max_overbreak : s->max_underbreak, PartKey(p.part),
                          p.angle_deg);
    }
  }
  out += fmt::sprintf("seconds: %.3f\n", m.seconds);
  return out;
}

std::vector<Eigen::Vector3f> CloudPoints(const io::ColorCloud& cloud) {
  std::vector<Eigen::Vector3f> points;
  points.reserve(cloud.size());
  for (const auto& p : cloud.points) points.emplace_back(p.x, p.y, p.z);
  return points;
}

// The stamp of the nearest camera position to each point (a grid of 1 m cells searched ring by
// ring): the cloud is voxel-filtered over frames, so a point's own frame is not kept.
std::vector<double> NearestStamps(const std::vector<Eigen::Vector3f>& points,
                                  const core::Trajectory& cameras) {
  constexpr double kCell = 1.0;  // metres
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
  auto key = [](std::int64_t x, std::int64_t y) { return (x << 32) ^ (y & 0xffffffff); };
  auto cell = [&](double v) { return static_cast<std::int64_t>(std::floor(v / kCell)); };
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const Eigen::Vector3d t = cameras[i].pose.translation();
    grid[key(cell(t.x()), cell(t.y()))].push_back(i);
  }
  std::vector<double> stamps(points.size(), 0.0);
  if (cameras.empty()) return stamps;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector3d p = points[k].cast<double>();
    const std::int64_t cx = cell(p.x()), cy = cell(p.y());
    double best = std::numeric_limits<double>::infinity();
    std::size_t at = 0;
    for (std::int64_t ring = 0; ring < 100000; ++ring) {
      // Every camera in a farther ring is at least (ring - 1) cells away.
      if (std::isfinite(best) && (ring - 1) * kCell > std::sqrt(best)) break;
      for (std::int64_t dx = -ring; dx <= ring; ++dx) {
        for (std::int64_t dy = -ring; dy <= ring; ++dy) {
          if (std::max(std::abs(dx), std::abs(dy)) != ring) continue;
          const auto it = grid.find(key(cx + dx, cy + dy));
          if (it == grid.end()) continue;
          for (std::size_t i : it->second) {
            const double d = (cameras[i].pose.translation() - p).squaredNorm();
            if (d < best) best = d, at = i;
          }
        }
      }
    }
    stamps[k] = cameras[at].stamp;
  }
  return stamps;
}

}  // namespace

fs::path DefaultDesign(const fs::path& workspace) {
  const io::Manifest manifest = io::ReadManifest(workspace);
  const fs::path design = manifest.sequence / "roadway.yaml";
  return fs::exists(design) ? design : fs::path();
}

ProfileReport Profile(const ProfileRequest& request) {
  core::RequireValid(request.options);
  const fs::path& ws = request.workspace;
  ProfileReport report;
  report.design = request.design.empty() ? DefaultDesign(ws) : request.design;
  if (report.design.empty()) {
    throw io::DataError(ws / "manifest.yaml", "",
                        "the sequence has no roadway.yaml; give the design with --design");
  }
  report.cloud = ws / "cloud.pcd";
  if (!fs::exists(report.cloud)) {
    throw io::DataError(report.cloud, "", "missing: run `headway octree WS` first");
  }
  const core::RoadwayDesign design = io::ReadRoadwayYaml(report.design);
  const io::ColorCloud cloud = io::ReadPointCloudPcd(report.cloud);
  const std::vector<Eigen::Vector3f> points = CloudPoints(cloud);
  // Profile chainage 0: the map origin, the body at the first frame.
  std::vector<float> deviation;
  survey::ProfileResult result =
      survey::ComputeProfiles(points, design, Eigen::Vector3d::Zero(), request.options, &deviation);
  if (result.sections.empty()) {
    throw io::DataError(
        report.cloud, "",
        fmt::sprintf("no point lies along the design's midline (%s)", report.design.string()));
  }
  const survey::DesignOutline outline(design.section());
  const fs::path out = request.out.empty() ? ws : request.out;
  fs::create_directories(out);
  report.summary = ProfilesSummary(result, request.options, report.design, report.cloud);
  const std::string csv = ProfilesCsv(result);
  io::WriteAtomically(out / "profiles.csv", [&](std::ostream& o) { o << csv; });
  io::WriteAtomically(out / "profiles_summary.txt", [&](std::ostream& o) { o << report.summary; });
  const std::string svg = survey::ProfileSheetSvg(result, outline);
  io::WriteAtomically(out / "profiles.svg", [&](std::ostream& o) { o << svg; });
  // The cloud coloured by its distance to the design; grey where it is no rock (objects, strays).
  std::vector<io::SurveyPoint> coloured(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double d = deviation[i];
    const bool rock = d <= request.options.max_overbreak && d >= -request.options.max_underbreak;
    const auto c = survey::DeviationColour(rock ? d : 1e9, 0.3, 1e8);
    coloured[i].xyz = points[i].cast<double>();
    coloured[i].r = c[0], coloured[i].g = c[1], coloured[i].b = c[2];
  }
  io::WritePly(out / "deviation.ply", coloured, &deviation, "deviation");
  // Pictures for the report: the breaks along the chainage, and the three worst sections each
  // way.
  io::WriteBytesAtomically(
      out / "profiles_chainage.png",
      io::EncodePicture(render::RenderChainagePlot(result, request.options.tolerance)));
  std::vector<std::size_t> worst;
  for (const bool over : {true, false}) {
    std::vector<std::size_t> order(result.sections.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      const auto& A = result.sections[a];
      const auto& B = result.sections[b];
      return over ? A.max_overbreak > B.max_overbreak : A.max_underbreak > B.max_underbreak;
    });
    std::size_t added = 0;  // three a way, none twice
    for (std::size_t i = 0; i < order.size() && added < 3; ++i) {
      if (std::find(worst.begin(), worst.end(), order[i]) != worst.end()) continue;
      worst.push_back(order[i]);
      ++added;
    }
  }
  io::WriteBytesAtomically(out / "profiles_worst.png",
                           io::EncodePicture(render::RenderSectionPanels(result, outline, worst)));
  if (out == ws) {
    io::RecordStage(ws, "profile", FlattenOptions(request.options), {report.cloud, report.design},
                    {"profiles.csv", "profiles_summary.txt", "profiles.svg", "deviation.ply",
                     "profiles_chainage.png", "profiles_worst.png"});
  }
  for (auto& s : result.sections) s.samples.clear();
  report.result = std::move(result);
  return report;
}

ExportReport Export(const ExportRequest& request) {
  if (request.las.empty() && request.ply.empty()) {
    throw std::invalid_argument("export: give --las FILE and/or --ply FILE");
  }
  if (request.frame != "auto" && request.frame != "map" && request.frame != "mine") {
    throw std::invalid_argument("export: --frame is auto, map or mine");
  }
  const fs::path& ws = request.workspace;
  io::ReadManifest(ws);  // a workspace
  const fs::path cloud_file = ws / "cloud.pcd";
  if (!fs::exists(cloud_file)) {
    throw io::DataError(cloud_file, "", "missing: run `headway octree WS` first");
  }
  const fs::path fit_file = ws / "control_fit.txt";
  const bool mine = request.frame == "mine" || (request.frame == "auto" && fs::exists(fit_file));
  core::Pose3 T_out_map;
  if (mine) {
    if (!fs::exists(fit_file)) {
      throw io::DataError(fit_file, "", "missing: run `headway pose WS --control FILE` first");
    }
    T_out_map = io::ReadControlFit(fit_file).T_mine_map;
  }
  const io::ColorCloud cloud = io::ReadPointCloudPcd(cloud_file);
  const std::vector<Eigen::Vector3f> points = CloudPoints(cloud);
  const fs::path poses = DefaultPosesFile(ws);
  const core::Trajectory cameras =
      fs::exists(poses) ? io::ReadTumTrajectory(poses) : core::Trajectory();
  const std::vector<double> stamps = NearestStamps(points, cameras);
  std::vector<io::SurveyPoint> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    out[i].xyz = T_out_map * points[i].cast<double>();
    out[i].r = cloud.points[i].r, out[i].g = cloud.points[i].g, out[i].b = cloud.points[i].b;
    out[i].time = stamps[i];
  }
  ExportReport report;
  report.points = out.size();
  report.frame = mine ? "mine" : "map";
  if (!request.las.empty()) {
    io::LasInfo info;
    info.wkt = mine ? "LOCAL_CS[\"Mine survey frame (headway pose --control)\","
                      "LOCAL_DATUM[\"Mine survey\",0],UNIT[\"metre\",1],"
                      "AXIS[\"X\",OTHER],AXIS[\"Y\",OTHER],AXIS[\"Z\",UP]]"
                    : "LOCAL_CS[\"Headway map frame (the body at the first frame)\","
                      "LOCAL_DATUM[\"Headway map\",0],UNIT[\"metre\",1],"
                      "AXIS[\"X\",OTHER],AXIS[\"Y\",OTHER],AXIS[\"Z\",UP]]";
    io::WriteLas(request.las, out, info);
  }
  if (!request.ply.empty()) io::WritePly(request.ply, out);
  return report;
}

}  // namespace headway::pipeline
