#include "headway/pipeline/report.hpp"

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "headway/io/atomic_file.hpp"
#include "headway/io/image_io.hpp"
#include "headway/io/map_server.hpp"
#include "headway/render/map_images.hpp"

namespace headway::pipeline {
namespace fs = std::filesystem;
namespace {

using Json = nlohmann::ordered_json;

// The stages' `key: value` summaries the reports show.
const std::vector<std::pair<std::string, std::string>> kSummaries = {
    {"odometry", "odometry_summary.txt"},
    {"optimize", "optimize_summary.txt"},
    {"octree", "octree_summary.txt"},
    {"grid", "grid_summary.txt"},
    {"plan", "plan_summary.txt"}};

std::map<std::string, std::string> ReadSummary(const fs::path& file) {
  std::map<std::string, std::string> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos || line[0] == '#') continue;
    std::string value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(' '));
    out[line.substr(0, colon)] = value;
  }
  return out;
}

std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string Base64(const std::vector<unsigned char>& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (bytes[i] << 16) | (bytes[i + 1] << 8) | bytes[i + 2];
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = bytes[i] << 16;
    out += {k[v >> 18], k[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (bytes[i] << 16) | (bytes[i + 1] << 8);
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
  }
  return out;
}

// The text with HTML's special characters escaped.
std::string Html(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

void WriteJson(const RunReport& run) {
  const fs::path& ws = run.workspace;
  Json doc;
  doc["sequence"] = run.sequence.string();
  doc["workspace"] = ws.string();
  doc["seconds_total"] = run.seconds;
  doc["depth_cache"] = {{"megabytes", run.depth_cache_mb}, {"hits", run.depth_cache_hits}};
  doc["stages"] = Json::array();
  for (const auto& s : run.stages) {
    doc["stages"].push_back({{"name", s.name},
                             {"status", s.status},
                             {"seconds", s.seconds},
                             {"peak_rss_mb", s.peak_rss_mb},
                             {"message", s.message}});
  }
  doc["summaries"] = Json::object();
  for (const auto& [stage, file] : kSummaries) {
    if (!fs::exists(ws / file)) continue;
    Json values = Json::object();
    for (const auto& [k, v] : ReadSummary(ws / file)) values[k] = v;
    doc["summaries"][stage] = values;
  }
  doc["evaluation"] = nullptr;
  if (fs::exists(ws / "evaluation.json")) {
    doc["evaluation"] = Json::parse(ReadText(ws / "evaluation.json"), nullptr, false);
  }
  // Messages may quote bytes of a file that are not UTF-8: replaced, not an error.
  const std::string text = doc.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
  io::WriteAtomically(ws / "report.json", [&](std::ostream& o) { o << text; });
}

void WriteHtml(const RunReport& run) {
  const fs::path& ws = run.workspace;
  std::ostringstream html;
  html << "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>Headway run report</title>"
          "<style>body{font-family:sans-serif;margin:2em;max-width:1100px}table{border-collapse:"
          "collapse}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}th{background:#eee}"
          "img{width:100%;border:1px solid #ccc;image-rendering:pixelated}h2{margin-top:1.5em}"
          "figure{margin:0}"
          ".pics{display:grid;grid-template-columns:1fr 1fr;gap:1em}details{margin:0.5em 0}"
          "summary{cursor:pointer;font-weight:bold}</style>"
          "</head><body><h1>Headway run report</h1>";
  html << "<p>Sequence <code>" << Html(run.sequence.string()) << "</code>, workspace <code>"
       << Html(ws.string()) << "</code>, " << run.seconds << " s in all.</p>";
  // Key figures first, then the pictures, then the details.
  auto summary_value = [&](const std::string& file, const std::string& key) -> std::string {
    if (!fs::exists(ws / file)) return "";
    for (const auto& [k, v] : ReadSummary(ws / file))
      if (k == key) return v;
    return "";
  };
  std::vector<std::pair<std::string, std::string>> figures;
  auto figure = [&](const std::string& name, const std::string& value) {
    if (!value.empty()) figures.emplace_back(name, value);
  };
  figure("frames", summary_value("odometry_summary.txt", "frames"));
  figure("keyframes", summary_value("odometry_summary.txt", "keyframes"));
  figure("frames lost by the odometry", summary_value("odometry_summary.txt", "lost_frames"));
  if (fs::exists(ws / "loops.txt")) {
    std::size_t loops = 0;
    std::ifstream in(ws / "loops.txt");
    for (std::string line; std::getline(in, line);) loops += !line.empty() && line[0] != '#';
    figure("loops closed", std::to_string(loops));
  }
  if (fs::exists(ws / "evaluation.txt")) {
    std::ifstream in(ws / "evaluation.txt");
    for (std::string key, value, unit; in >> key >> value && std::getline(in, unit);) {
      if (key == "absolute_translational_error.rmse") figure("ATE RMSE", value + unit);
      if (key == "translational_error.rmse") figure("RPE translation RMSE", value + unit);
      if (key == "rotational_error.rmse") figure("RPE rotation RMSE", value + unit);
    }
  }
  figure("global path length (m)", summary_value("plan_summary.txt", "path_length_m"));
  figure("local planner outcome", summary_value("plan_summary.txt", "local_outcome"));
  figure("local planner minimum clearance (m)",
         summary_value("plan_summary.txt", "local_min_clearance_m"));
  if (!figures.empty()) {
    html << "<h2>Key figures</h2><table>";
    for (const auto& [k, v] : figures) {
      html << "<tr><td>" << Html(k) << "</td><td>" << Html(v) << "</td></tr>";
    }
    html << "</table>";
  }
  std::ostringstream pictures;
  auto image = [&](const std::string& title, const std::vector<unsigned char>& png) {
    if (png.empty()) return;
    pictures << "<figure><img alt=\"" << title << "\" src=\"data:image/png;base64," << Base64(png)
             << "\"><figcaption>" << title << "</figcaption></figure>";
  };
  auto file_bytes = [&](const std::string& name) {
    const std::string t = ReadText(ws / name);
    return std::vector<unsigned char>(t.begin(), t.end());
  };
  if (fs::exists(ws / "ate.png"))
    image("Trajectory against the ground truth", file_bytes("ate.png"));
  if (fs::exists(ws / "grid.yaml")) {
    image("Laser grid",
          io::EncodePicture(render::RenderOccupancy(io::ReadOccupancyMap(ws / "grid.yaml"))));
  }
  if (fs::exists(ws / "plan.png")) image("Cost map and plan", file_bytes("plan.png"));
  if (fs::exists(ws / "octree_top.png")) {
    image("Octree slice and cloud from above", file_bytes("octree_top.png"));
  }
  if (!pictures.str().empty()) {
    html << "<h2>Pictures</h2><div class=\"pics\">" << pictures.str() << "</div>";
  }
  if (fs::exists(ws / "profiles_summary.txt")) {
    // The survey: over- and under-break along the chainage, the worst sections, the summary.
    html << "<h2>Roadway survey</h2><table>";
    for (const char* key : {"sections", "mean_coverage", "overbreak_volume_m3",
                            "underbreak_volume_m3", "tolerance_m"}) {
      html << "<tr><td>" << key << "</td><td>" << Html(summary_value("profiles_summary.txt", key))
           << "</td></tr>";
    }
    html << "</table>";
    if (fs::exists(ws / "profiles_chainage.png")) {
      html << "<figure><img alt=\"breaks along the chainage\" src=\"data:image/png;base64,"
           << Base64(file_bytes("profiles_chainage.png"))
           << "\"><figcaption>Over- and under-break along the chainage</figcaption></figure>";
    }
    if (fs::exists(ws / "profiles_worst.png")) {
      html << "<figure><img alt=\"worst sections\" src=\"data:image/png;base64,"
           << Base64(file_bytes("profiles_worst.png"))
           << "\"><figcaption>The worst sections: three of over-break, three of under-break "
              "(profiles.svg has them all)</figcaption></figure>";
    }
    html << "<details><summary>Survey summary: runs beyond the tolerance, worst sections"
            "</summary><pre>"
         << Html(ReadText(ws / "profiles_summary.txt")) << "</pre></details>";
  }
  html << "<h2>Stages</h2><table><tr><th>stage</th><th>status</th><th>seconds</th>"
          "<th>peak memory (MB)</th><th>note</th></tr>";
  for (const auto& s : run.stages) {
    html << "<tr><td>" << s.name << "</td><td>" << s.status << "</td><td>" << s.seconds
         << "</td><td>" << s.peak_rss_mb << "</td><td>" << Html(s.message) << "</td></tr>";
  }
  html << "</table>";
  if (fs::exists(ws / "evaluation.txt")) {
    html << "<details><summary>Accuracy against the ground truth, in full</summary><pre>"
         << Html(ReadText(ws / "evaluation.txt")) << "</pre></details>";
  }
  for (const auto& [stage, file] : kSummaries) {
    if (!fs::exists(ws / file)) continue;
    html << "<details><summary>" << stage << " summary</summary><table>";
    for (const auto& [k, v] : ReadSummary(ws / file)) {
      html << "<tr><td>" << Html(k) << "</td><td>" << Html(v) << "</td></tr>";
    }
    html << "</table></details>";
  }
  html << "</body></html>\n";
  const std::string text = html.str();
  io::WriteAtomically(ws / "report.html", [&](std::ostream& o) { o << text; });
}

}  // namespace

void WriteRunReports(const RunReport& run) {
  WriteJson(run);
  WriteHtml(run);
}

}  // namespace headway::pipeline
