// headway_baseline METRICS BASELINE.json: compares measured metrics (lines `name value`) with the
// regression baseline (`{"name": {"value": v, "tolerance": t, "better": "lower"|"higher"}}`),
// prints a table and exits 1 when a metric regressed beyond its tolerance or is missing.

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: headway_baseline METRICS BASELINE.json\n";
    return 2;
  }
  std::map<std::string, double> measured;
  std::ifstream in(argv[1]);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string name;
    double value = 0;
    if (s >> name >> value) measured[name] = value;
  }
  YAML::Node base;
  try {
    base = YAML::LoadFile(argv[2]);  // JSON is YAML
  } catch (const std::exception& e) {
    std::cerr << "headway_baseline: " << argv[2] << ": " << e.what() << "\n";
    return 1;
  }
  int failures = 0, checked = 0;
  std::printf("%-36s %12s %12s %10s  %s\n", "metric", "baseline", "measured", "tolerance",
              "result");
  for (const auto& kv : base) {
    const std::string name = kv.first.as<std::string>();
    const auto it = measured.find(name);
    if (it == measured.end()) continue;  // measured by another script
    const double v = kv.second["value"].as<double>();
    const double tol = kv.second["tolerance"].as<double>();
    const bool lower = kv.second["better"].as<std::string>("lower") == "lower";
    const double m = it->second;
    const bool ok = lower ? m <= v + tol : m >= v - tol;
    ++checked;
    failures += !ok;
    std::printf("%-36s %12.5g %12.5g %10.3g  %s\n", name.c_str(), v, m, tol,
                ok ? (((lower ? m < v - tol : m > v + tol)) ? "better" : "ok") : "REGRESSION");
  }
  for (const auto& [name, value] : measured) {
    if (!base[name]) {
      std::printf("%-36s %12s %12.5g %10s  %s\n", name.c_str(), "-", value, "-", "no baseline");
      ++failures;
    }
  }
  std::printf("%d metric(s) checked, %d failed\n", checked, failures);
  return failures ? 1 : 0;
}
