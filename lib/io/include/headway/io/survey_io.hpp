#pragma once
// Point clouds for survey software: LAS 1.4 (ASPRS, point data record format 7) and binary PLY
// with colours and an optional scalar per point (CloudCompare reads it as a scalar field).
// Coordinates are doubles in metres in whatever frame the caller gives (the map frame, or the
// mine survey frame); writers are atomic.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace headway::io {

struct SurveyPoint {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();  // metres
  std::uint8_t r = 0, g = 0, b = 0;
  std::uint16_t intensity = 0;  // 0 where the sensor gives none (RGB-D)
  double time = 0.0;            // seconds (LAS GPS time field)
};

struct LasInfo {
  // OGC WKT of the coordinate reference system (LAS 1.4 requires WKT for formats 6-10); a
  // LOCAL_CS naming the frame for a map frame.
  std::string wkt;
  std::string software = "headway";  // Generating Software, at most 31 characters
  double scale = 0.001;              // metres per coordinate unit (1 mm)
};

// LAS 1.4, point data record format 7 (x, y, z, intensity, return 1 of 1, GPS time, RGB scaled to
// 16 bits), with the WKT as a LASF_Projection VLR (record 2112), scale `scale` on every axis and
// offsets at the bounds' centre rounded to whole metres, bounds of the scaled points, and the
// creation date left 0 (unknown) so that the same points give the same bytes.
void WriteLas(const std::filesystem::path& file, const std::vector<SurveyPoint>& points,
              const LasInfo& info);

// Binary little-endian PLY: double x, y, z, uchar red, green, blue, and, when `scalar` is not
// null (one value per point), a float property named `scalar_name`.
void WritePly(const std::filesystem::path& file, const std::vector<SurveyPoint>& points,
              const std::vector<float>* scalar = nullptr, const std::string& scalar_name = {});

}  // namespace headway::io
