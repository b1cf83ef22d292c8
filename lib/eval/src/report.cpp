#include "headway/eval/report.hpp"

#include <fmt/printf.h>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace headway::eval {
namespace {

std::string Num(double v) {
  if (!std::isfinite(v)) return "null";
  std::string buf;
  buf = fmt::sprintf("%.9g", v);
  return buf;
}

void StatsLines(std::ostringstream& out, const std::string& prefix, const ErrorStats& s,
                const char* unit) {
  std::string buf;
  const std::pair<const char*, double> rows[] = {{"rmse", s.rmse},     {"mean", s.mean},
                                                 {"median", s.median}, {"std", s.std},
                                                 {"min", s.min},       {"max", s.max}};
  for (const auto& [name, value] : rows) {
    buf = fmt::sprintf("%s.%s %f %s\n", prefix.c_str(), name, value, unit);
    out << buf;
  }
}

}  // namespace

std::string ToText(const EvaluationReport& r) {
  std::ostringstream out;
  std::string buf;
  if (r.ate) {
    out << "compared_pose_pairs " << r.ate->error.count << " pairs\n";
    StatsLines(out, "absolute_translational_error", r.ate->error, "m");
    if (r.ate->alignment.scale != 1.0) {
      buf = fmt::sprintf("alignment.scale %f\n", r.ate->alignment.scale);
      out << buf;
    }
  }
  if (r.rpe) {
    buf = fmt::sprintf("relative_pose_error.delta %g %s\n", r.rpe_options.delta,
                       DeltaUnitName(r.rpe_options.unit).c_str());
    out << buf;
    out << "compared_pose_pairs " << r.rpe->translation.count << " pairs\n";
    StatsLines(out, "translational_error", r.rpe->translation, "m");
    buf = fmt::sprintf("translational_relative_pose_gt.rmse %f m\n", r.rpe->gt_translation.rmse);
    out << buf;
    StatsLines(out, "rotational_error", r.rpe->rotation_deg, "deg");
  }
  for (const auto& d : r.drift) {
    buf = fmt::sprintf("drift.%gm %f %% %f deg/m over %zu segments\n", d.length_m, d.trans_pct,
                       d.rot_deg_per_m, d.segments);
    out << buf;
  }
  if (r.relations) {
    const auto& x = *r.relations;
    buf = fmt::sprintf(
        "relations %zu compared, %zu skipped\nrelations.translational_error %f +- %f m\n"
        "relations.rotational_error %f +- %f deg\n"
        "relations.max_translational_error %f m\nrelations.max_rotational_error %f deg\n",
        x.translation.count, x.skipped, x.translation.mean, x.translation.std, x.rotation_deg.mean,
        x.rotation_deg.std, x.translation.max, x.rotation_deg.max);
    out << buf;
  }
  return out.str();
}

std::string ToJson(const EvaluationReport& r) {
  std::ostringstream out;
  std::vector<std::string> sections;
  if (r.ate) {
    const auto& e = r.ate->error;
    sections.push_back("\"ate\": {\"rmse\": " + Num(e.rmse) + ", \"mean\": " + Num(e.mean) +
                       ", \"median\": " + Num(e.median) + ", \"std\": " + Num(e.std) +
                       ", \"min\": " + Num(e.min) + ", \"max\": " + Num(e.max) +
                       ", \"pairs\": " + std::to_string(e.count) + "}");
  }
  if (r.rpe) {
    const auto& t = r.rpe->translation;
    const auto& a = r.rpe->rotation_deg;
    sections.push_back(
        "\"rpe\": {\"trans_rmse\": " + Num(t.rmse) + ", \"trans_mean\": " + Num(t.mean) +
        ", \"rot_rmse_deg\": " + Num(a.rmse) + ", \"rot_mean_deg\": " + Num(a.mean) +
        ", \"delta\": " + Num(r.rpe_options.delta) + ", \"unit\": \"" +
        DeltaUnitName(r.rpe_options.unit) + "\", \"pairs\": " + std::to_string(t.count) + "}");
  }
  if (!r.drift.empty()) {
    std::string s = "\"drift\": [";
    for (std::size_t k = 0; k < r.drift.size(); ++k) {
      const auto& d = r.drift[k];
      s += (k ? ", " : "") + std::string("{\"length_m\": ") + Num(d.length_m) +
           ", \"trans_pct\": " + Num(d.trans_pct) + ", \"rot_deg_per_m\": " + Num(d.rot_deg_per_m) +
           ", \"segments\": " + std::to_string(d.segments) + "}";
    }
    sections.push_back(s + "]");
  }
  if (r.relations) {
    const auto& x = *r.relations;
    sections.push_back("\"relations\": {\"trans_mean\": " + Num(x.translation.mean) +
                       ", \"trans_std\": " + Num(x.translation.std) + ", \"rot_mean_deg\": " +
                       Num(x.rotation_deg.mean) + ", \"rot_std_deg\": " + Num(x.rotation_deg.std) +
                       ", \"trans_max\": " + Num(x.translation.max) +
                       ", \"rot_max_deg\": " + Num(x.rotation_deg.max) +
                       ", \"count\": " + std::to_string(x.translation.count) +
                       ", \"skipped\": " + std::to_string(x.skipped) + "}");
  }
  if (r.ate) {
    const auto& al = r.ate->alignment;
    std::string rot = "[";
    for (int i = 0; i < 3; ++i) {
      rot += (i ? ", [" : "[") + Num(al.rotation(i, 0)) + ", " + Num(al.rotation(i, 1)) + ", " +
             Num(al.rotation(i, 2)) + "]";
    }
    rot += "]";
    sections.push_back("\"alignment\": {\"rotation\": " + rot + ", \"translation\": [" +
                       Num(al.translation.x()) + ", " + Num(al.translation.y()) + ", " +
                       Num(al.translation.z()) + "], \"scale\": " + Num(al.scale) + "}");
  }
  out << "{";
  for (std::size_t k = 0; k < sections.size(); ++k) out << (k ? ",\n " : "") << sections[k];
  out << "}\n";
  return out.str();
}

}  // namespace headway::eval
