#include "headway/io/roadway_io.hpp"

#include <fmt/printf.h>

#include <cstdio>
#include <fstream>

#include "headway/io/atomic_file.hpp"
#include "headway/io/error.hpp"
#include "text_reader.hpp"
#include "yaml_util.hpp"

namespace headway::io {
namespace fs = std::filesystem;
namespace {

constexpr const char* kBodyPoseHeader =
    "timestamp,yaw_deg,pitch_deg,roll_deg,x,y,z,chainage,lateral,vertical,heading_error_deg";

std::vector<double> Point(const internal::YamlMap& map, const YAML::Node& node, std::size_t n,
                          const std::string& what) {
  if (!node.IsSequence() || node.size() != n)
    map.Fail(node, what + " must have " + std::to_string(n) + " numbers");
  std::vector<double> v;
  for (const auto& item : node) {
    double x = 0.0;
    if (!item.IsScalar() || !YAML::convert<double>::decode(item, x) || !std::isfinite(x)) {
      map.Fail(item, what + " must hold finite numbers");
    }
    v.push_back(x);
  }
  return v;
}

void WriteYamlText(const fs::path& file, const YAML::Emitter& out) {
  const std::string text = std::string(out.c_str()) + "\n";
  WriteAtomically(file, [&](std::ostream& o) { o << text; });
}

}  // namespace

core::RoadwayDesign ReadRoadwayYaml(const fs::path& file) {
  const YAML::Node root = internal::LoadYamlFile(file);
  internal::YamlMap map(file, root, "");
  const YAML::Node midline = map.Get("midline");
  if (!midline.IsSequence() || midline.size() < 2) {
    map.Fail(midline, "midline must be a list of at least two [x, y, z] points");
  }
  std::vector<Eigen::Vector3d> points;
  for (const auto& p : midline) {
    const auto v = Point(map, p, 3, "a midline point");
    const Eigen::Vector3d q(v[0], v[1], v[2]);
    if (!points.empty() && (q - points.back()).norm() < 1e-9) {
      map.Fail(p, "midline points must be distinct");
    }
    points.push_back(q);
  }
  internal::YamlMap s(file, map.Get("section"), "section");
  core::CrossSection section;
  const std::string shape = s.String("shape", "rectangle");
  const auto parsed = core::ParseSectionShape(shape);
  if (!parsed)
    s.Fail(s.Get("shape"), "section.shape must be rectangle or arch, not '" + shape + "'");
  section.shape = *parsed;
  section.width = s.Double("width", section.width);
  section.height = s.Double("height", section.height);
  section.arch_radius = s.Double("arch_radius", section.width / 2.0);
  if (!(section.width > 0 && section.height > 0 && section.arch_radius > 0)) {
    s.Fail(map.Get("section"), "section sizes must be positive");
  }
  s.RejectUnknownKeys();
  map.RejectUnknownKeys();
  return core::RoadwayDesign(std::move(points), section);
}

void WriteRoadwayYaml(const fs::path& file, const core::RoadwayDesign& design) {
  YAML::Emitter out;
  out.SetDoublePrecision(9);
  out << YAML::BeginMap << YAML::Key << "midline" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : design.midline()) internal::EmitDoubles(out, {p.x(), p.y(), p.z()});
  out << YAML::EndSeq;
  const auto& s = design.section();
  out << YAML::Key << "section" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "shape" << YAML::Value << core::SectionShapeName(s.shape);
  out << YAML::Key << "width" << YAML::Value << s.width;
  out << YAML::Key << "height" << YAML::Value << s.height;
  out << YAML::Key << "arch_radius" << YAML::Value << s.arch_radius;
  out << YAML::EndMap << YAML::EndMap;
  WriteYamlText(file, out);
}

std::vector<core::Obstacle> ReadObstacles(const fs::path& file) {
  const YAML::Node root = internal::LoadYamlFile(file);
  std::vector<core::Obstacle> list;
  if (root.IsNull()) return list;
  if (!root.IsSequence()) {
    throw DataError(file, internal::LineOf(root), "obstacles must be a list of maps");
  }
  for (const auto& node : root) {
    internal::YamlMap m(file, node, "obstacle");
    core::Obstacle o;
    o.id = m.String("id", std::to_string(list.size()));
    if (m.Has("polygon")) {
      const YAML::Node poly = m.Get("polygon");
      if (!poly.IsSequence() || poly.size() < 3) m.Fail(poly, "polygon needs at least 3 points");
      for (const auto& p : poly) {
        const auto v = Point(m, p, 2, "a polygon point");
        o.polygon.emplace_back(v[0], v[1]);
      }
    } else {
      o.radius = m.Double("radius");
      if (!(o.radius > 0)) m.Fail(m.Get("radius"), "radius must be positive");
    }
    const auto pos = Point(m, m.Get("position"), 2, "position");
    o.position = {pos[0], pos[1]};
    o.appear = m.Double("appear", 0.0);
    o.vanish = m.Double("vanish", 1e9);
    if (o.vanish < o.appear) m.Fail(node, "vanish must not precede appear");
    if (m.Has("velocity")) {
      const auto vel = Point(m, m.Get("velocity"), 2, "velocity");
      o.velocity = {vel[0], vel[1]};
    }
    m.RejectUnknownKeys();
    list.push_back(std::move(o));
  }
  return list;
}

void WriteObstacles(const fs::path& file, const std::vector<core::Obstacle>& list) {
  YAML::Emitter out;
  out.SetDoublePrecision(9);
  out << YAML::BeginSeq;
  for (const auto& o : list) {
    out << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << o.id;
    if (!o.polygon.empty()) {
      out << YAML::Key << "polygon" << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (const auto& p : o.polygon) internal::EmitDoubles(out, {p.x(), p.y()});
      out << YAML::EndSeq;
    } else {
      out << YAML::Key << "radius" << YAML::Value << o.radius;
    }
    out << YAML::Key << "position" << YAML::Value;
    internal::EmitDoubles(out, {o.position.x(), o.position.y()});
    out << YAML::Key << "appear" << YAML::Value << o.appear;
    out << YAML::Key << "vanish" << YAML::Value << o.vanish;
    out << YAML::Key << "velocity" << YAML::Value;
    internal::EmitDoubles(out, {o.velocity.x(), o.velocity.y()});
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  WriteYamlText(file, out);
}

BodyPoseRow ToBodyPoseRow(double stamp, const core::BodyPoseReport& r) {
  BodyPoseRow row;
  row.stamp = stamp;
  row.yaw_deg = r.yaw_deg;
  row.pitch_deg = r.pitch_deg;
  row.roll_deg = r.roll_deg;
  row.x = r.position.x();
  row.y = r.position.y();
  row.z = r.position.z();
  if (r.has_deviation) {
    row.deviation = BodyPoseDeviation{r.offset.chainage, r.offset.lateral, r.offset.vertical,
                                      r.heading_error_deg};
  }
  return row;
}

std::vector<ControlPoint> ReadControlPoints(const fs::path& file) {
  std::vector<ControlPoint> points;
  for (const auto& line : internal::ReadTokenizedLines(file)) {
    internal::LineParser p(file, line);
    p.ExpectCount(6, "map_x map_y map_z mine_x mine_y mine_z");
    points.push_back(
        {{p.Double(0), p.Double(1), p.Double(2)}, {p.Double(3), p.Double(4), p.Double(5)}});
  }
  if (points.size() < 3) throw DataError(file, "", "needs at least 3 control points");
  return points;
}

std::vector<BodyPoseRow> ReadBodyPoseCsv(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw DataError(file, "", "cannot open");
  std::string header;
  if (!std::getline(in, header)) throw DataError(file, "", "empty file");
  if (!header.empty() && header.back() == '\r') header.pop_back();
  if (header != kBodyPoseHeader) {
    throw DataError(file, 1, std::string("header must be '") + kBodyPoseHeader + "'");
  }
  std::vector<BodyPoseRow> rows;
  std::string line;
  std::size_t number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      fields.push_back(line.substr(start, comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (fields.size() != 11) {
      throw DataError(file, number,
                      "expected 11 comma-separated fields, found " + std::to_string(fields.size()));
    }
    double v[11];
    bool has_deviation = true;
    for (int i = 0; i < 11; ++i) {
      if (i >= 7 && fields[i].empty()) {
        has_deviation = false;
        continue;
      }
      if (!internal::ParseDouble(fields[i], v[i]) || !std::isfinite(v[i])) {
        throw DataError(file, number, "field " + std::to_string(i + 1) + " is not a number");
      }
    }
    BodyPoseRow row{v[0], v[1], v[2], v[3], v[4], v[5], v[6], std::nullopt};
    if (has_deviation) row.deviation = BodyPoseDeviation{v[7], v[8], v[9], v[10]};
    rows.push_back(row);
  }
  return rows;
}

void WriteBodyPoseCsv(const fs::path& file, const std::vector<BodyPoseRow>& rows) {
  WriteAtomically(file, [&](std::ostream& out) {
    out << kBodyPoseHeader << "\n";
    std::string buf;
    for (const auto& r : rows) {
      buf = fmt::sprintf("%.6f,%.4f,%.4f,%.4f,%.6f,%.6f,%.6f", r.stamp, r.yaw_deg, r.pitch_deg,
                         r.roll_deg, r.x, r.y, r.z);
      out << buf;
      if (r.deviation) {
        buf = fmt::sprintf(",%.6f,%.6f,%.6f,%.4f\n", r.deviation->chainage, r.deviation->lateral,
                           r.deviation->vertical, r.deviation->heading_error_deg);
        out << buf;
      } else {
        out << ",,,,\n";
      }
    }
  });
}

void WriteControlFit(const fs::path& file, const ControlFitFile& fit) {
  const Eigen::Vector3d& t = fit.T_mine_map.translation();
  const Eigen::Quaterniond& q = fit.T_mine_map.rotation();
  const std::string text = fmt::sprintf(
      "control_points_rms_m: %.6f\ncontrol_points_max_m: %.6f\n"
      "T_mine_map: [%.6f, %.6f, %.6f, %.9f, %.9f, %.9f, %.9f]\n",
      fit.rms, fit.max, t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
  WriteAtomically(file, [&](std::ostream& o) { o << text; });
}

ControlFitFile ReadControlFit(const fs::path& file) {
  const internal::YamlMap m(file, internal::LoadYamlFile(file), "");
  ControlFitFile fit;
  fit.rms = m.Double("control_points_rms_m");
  fit.max = m.Double("control_points_max_m");
  fit.T_mine_map = m.Pose("T_mine_map");
  m.RejectUnknownKeys();
  return fit;
}

}  // namespace headway::io
