// The survey stage on synthetic clouds with exact truth: the design outline's geometry, and
// profiles of a cut roadway (over-break on the left wall, under-break in the roof) with noise,
// strays, a cable tray along the wall and equipment standing in front of it.
#include "headway/survey/profile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "headway/core/roadway.hpp"
#include "headway/survey/outline.hpp"

namespace headway::survey {
namespace {

core::CrossSection Rectangle() { return {core::SectionShape::kRectangle, 4.5, 3.5, 2.25}; }

TEST(DesignOutline, RectangleGeometryAndSigns) {
  const DesignOutline o(Rectangle());
  EXPECT_DOUBLE_EQ(o.Area(), 4.5 * 3.5);
  EXPECT_DOUBLE_EQ(o.Length(), 2 * 4.5 + 2 * 3.5);
  // 0.2 m beyond the left wall at mid height: over-break, on the left wall.
  auto n = o.Locate({-2.45, 1.75});
  EXPECT_NEAR(n.distance, 0.2, 1e-12);
  EXPECT_EQ(n.part, OutlinePart::kLeftWall);
  EXPECT_NEAR(o.AngleAt(n.along), -90.0, 1e-9);
  // 0.15 m under the roof: under-break, on the roof, at the crown.
  n = o.Locate({0.0, 3.35});
  EXPECT_NEAR(n.distance, -0.15, 1e-12);
  EXPECT_EQ(n.part, OutlinePart::kRoof);
  EXPECT_NEAR(o.AngleAt(n.along), 0.0, 1e-9);
  EXPECT_NEAR(o.AngleAt(o.Locate({2.3, 1.75}).along), 90.0, 1e-9);
  EXPECT_NEAR(std::abs(o.AngleAt(o.Locate({0.0, -0.1}).along)), 180.0, 1e-9);
  // PointAt and NormalAt walk the outline: floor left to right, up the right wall.
  EXPECT_NEAR((o.PointAt(1.0) - Eigen::Vector2d(-1.25, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((o.PointAt(4.5 + 1.0) - Eigen::Vector2d(2.25, 1.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((o.NormalAt(4.5 + 1.0) - Eigen::Vector2d(1.0, 0.0)).norm(), 0.0, 1e-12);
}

// The arch's area against the shoelace area of its own outline, and a point above the arc.
TEST(DesignOutline, ArchAreaAndArc) {
  const DesignOutline o({core::SectionShape::kArch, 4.5, 3.5, 2.5});
  double shoelace = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d a = o.PointAt(o.Length() * i / n),
                          b = o.PointAt(o.Length() * (i + 1) / n);
    shoelace += a.x() * b.y() - b.x() * a.y();
  }
  EXPECT_NEAR(0.5 * std::abs(shoelace), o.Area(), 1e-4);
  const auto above = o.Locate({0.0, 3.6});
  EXPECT_NEAR(above.distance, 0.1, 1e-9);
  EXPECT_EQ(above.part, OutlinePart::kRoof);
}

// A straight roadway along +Y (design chainage = y + 5), its surface sampled every 2 cm with
// 1 cm noise: the left wall 0.25 m out from profile chainage 6 to 9, the roof 0.15 m down from 13
// to 15; 1 % stray points anywhere; a cable tray (0.3 m deep, 8 cm thick) on the left wall at
// 2.6 m; equipment (a box 0.8 m deep, 1 m tall) in front of the left wall from 18 to 20, the
// wall behind it also seen.
struct Cut {
  std::vector<Eigen::Vector3f> points;
  core::RoadwayDesign design;
};
Cut CutRoadway(std::uint32_t seed, bool equipment) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Cut c{{}, core::RoadwayDesign({{0, -5, 0}, {0, 30, 0}}, Rectangle())};
  auto add = [&](double x, double y, double z) {
    c.points.emplace_back(x + noise(rng), y + noise(rng), z + noise(rng));
  };
  for (double y = 0.0; y < 25.0; y += 0.02) {
    const double left = -2.25 - ((y >= 6 && y <= 9) ? 0.25 : 0.0);
    const double roof = 3.5 - ((y >= 13 && y <= 15) ? 0.15 : 0.0);
    for (double t = 0.0; t < 1.0; t += 0.005) {
      add(-2.25 + 4.5 * t, y, 0.0);                                     // floor
      add(2.25, y, roof * t);                                           // right wall
      add(left + (2.25 - left) * t, y, roof);                           // roof
      add(left, y, roof * t);                                           // left wall
      if (u(rng) < 0.01) add(-3 + 6 * u(rng), y, -0.5 + 4.5 * u(rng));  // a stray
    }
    for (double t = 0.0; t < 1.0; t += 0.05) {  // the tray: its face and underside
      add(left + 0.3, y, 2.56 + 0.08 * t);
      add(left + 0.3 * t, y, 2.56);
    }
    if (equipment && y >= 18 && y <= 20) {
      for (double t = 0.0; t < 1.0; t += 0.02) {
        add(left + 0.8, y, 1.0 * t);  // its face
        add(left + 0.8 * t, y, 1.0);  // its top
      }
    }
  }
  return c;
}

const Section* At(const ProfileResult& r, double chainage) {
  for (const auto& s : r.sections) {
    if (std::abs(s.chainage - chainage) < 1e-6) return &s;
  }
  return nullptr;
}

// The profile stage's midline search (nearest segments first, stopping at the first farther
// than the nearest found) gives the full search's offsets to the bit: a curving, climbing
// midline, points anywhere within 8 m, and points level with a bend's vertices, where two
// segments are equally near (the lower index wins in both).
TEST(RoadwayDesign, LocateNearestFirstIsLocateAmong) {
  std::vector<Eigen::Vector3d> midline;
  for (int k = 0; k <= 80; ++k) {
    const double a = 0.01 * k;  // a bend of 0.8 rad over 40 m, then straight on
    midline.emplace_back(50.0 * (1.0 - std::cos(a)), 50.0 * std::sin(a), 0.02 * k);
  }
  for (int k = 1; k <= 20; ++k) midline.push_back(midline.back() + Eigen::Vector3d(0.3, 0.4, 0.0));
  const core::RoadwayDesign design(midline, Rectangle());
  std::vector<std::size_t> all(design.Segments());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 4000; ++k) {
    const Eigen::Vector3d on = midline[static_cast<std::size_t>(k) % midline.size()];
    points.push_back(on + Eigen::Vector3d(8.0 * u(rng), 8.0 * u(rng), 3.0 * u(rng)));
  }
  for (std::size_t i = 1; i + 1 < midline.size(); ++i) {
    // Outside the bend, level with vertex i: both its segments' nearest point is the vertex.
    const Eigen::Vector3d in = midline[i] - midline[i - 1], out = midline[i + 1] - midline[i];
    const Eigen::Vector2d bisector = (in.head<2>().normalized() - out.head<2>().normalized());
    if (bisector.norm() < 1e-9) continue;
    points.push_back(midline[i] +
                     2.0 * Eigen::Vector3d(bisector.x(), bisector.y(), 0.0).normalized());
  }
  int ties = 0;
  for (const Eigen::Vector3d& p : points) {
    // A cell centre within half a diagonal (0.7 m) of the point, as the stage's grid has.
    const Eigen::Vector3d c = p + Eigen::Vector3d(0.49 * u(rng), 0.49 * u(rng), 0.0);
    std::vector<core::RoadwayDesign::Candidate> candidates;
    for (std::size_t i = 0; i < all.size(); ++i) {
      const Eigen::Vector2d a = midline[i].head<2>(), d = midline[i + 1].head<2>() - a;
      const double f = std::clamp((c.head<2>() - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      const double from_centre = (a + f * d - c.head<2>()).norm();
      candidates.push_back({i, std::max(0.0, from_centre - 0.7071068)});
    }
    std::sort(candidates.begin(), candidates.end(),
              [](const auto& x, const auto& y) { return x.min_distance < y.min_distance; });
    const core::MidlineOffset want = design.LocateAmong(p, all);
    const core::MidlineOffset got = design.LocateNearestFirst(p, candidates);
    ASSERT_EQ(got.chainage, want.chainage);
    ASSERT_EQ(got.lateral, want.lateral);
    ASSERT_EQ(got.vertical, want.vertical);
    ASSERT_EQ(got.heading, want.heading);
    ASSERT_EQ(got.grade, want.grade);
    for (std::size_t i = 1; i < midline.size() - 1; ++i) {
      if ((p - midline[i]).head<2>().norm() < 2.0 + 1e-9 &&
          (p - midline[i]).head<2>().norm() > 2.0 - 1e-9)
        ++ties;
    }
  }
  EXPECT_GT(ties, 50);  // the vertex points were tried
}

TEST(Profiles, CutRoadwayWithExactTruth) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const Cut c = CutRoadway(seed, true);
    ProfileOptions o;
    // Chainage 0 at y = 0: the map origin.
    const ProfileResult r = ComputeProfiles(c.points, c.design, Eigen::Vector3d::Zero(), o);
    ASSERT_GE(r.sections.size(), 48u);
    for (const Section& s : r.sections) {
      if (s.chainage < 0.5 || s.chainage > 24.5) continue;
      SCOPED_TRACE(::testing::Message() << "seed " << seed << " chainage " << s.chainage);
      EXPECT_GT(s.coverage, 0.95);
      EXPECT_NEAR(s.design_area, 15.75, 1e-9);
      if (s.chainage >= 6.25 && s.chainage <= 8.75) {
        EXPECT_NEAR(s.max_overbreak, 0.25, 0.01);
        EXPECT_EQ(s.max_overbreak_at.part, OutlinePart::kLeftWall);
        EXPECT_NEAR(s.overbreak_area, 0.25 * 3.5, 0.1 * 0.25 * 3.5);
        EXPECT_NEAR(s.centre_offset_across, -0.125, 0.01);
      } else if (s.chainage >= 13.25 && s.chainage <= 14.75) {
        EXPECT_NEAR(s.max_underbreak, 0.15, 0.01);
        EXPECT_EQ(s.max_underbreak_at.part, OutlinePart::kRoof);
        EXPECT_NEAR(s.underbreak_area, 0.15 * 4.5, 0.1 * 0.15 * 4.5);
        EXPECT_NEAR(s.centre_offset_up, -0.075, 0.01);
      } else if ((s.chainage < 5.0 || s.chainage > 10.0) &&
                 (s.chainage < 12.0 || s.chainage > 16.0)) {
        // Neither the tray nor the equipment (with the wall seen behind it) is a break.
        EXPECT_LT(s.max_overbreak, 0.03);
        EXPECT_LT(s.max_underbreak, 0.03);
      }
    }
    // Volumes: 0.875 m2 over 3 m and 0.675 m2 over 2 m, within what sections 0.5 m apart can
    // tell (the trapezoids at each end of a segment: every x area), plus what the noise adds
    // (each bin's |median| of 1 cm noise: at most 0.05 m2 a section over the 25 m).
    const double noise = 0.05 * 25.0;
    EXPECT_GT(r.summary.overbreak_volume, 0.875 * 3.0 - 0.5 * 0.875);
    EXPECT_LT(r.summary.overbreak_volume, 0.875 * 3.0 + 0.5 * 0.875 + noise);
    EXPECT_GT(r.summary.underbreak_volume, 0.675 * 2.0 - 0.5 * 0.675);
    EXPECT_LT(r.summary.underbreak_volume, 0.675 * 2.0 + 0.5 * 0.675 + noise);
    ASSERT_NE(At(r, 7.5), nullptr);
  }
}

// Equipment that hides the wall behind it: the bins it covers are unobserved (coverage falls),
// and no under-break is reported for them.
TEST(Profiles, EquipmentHidingTheWallIsNoUnderbreak) {
  Cut c = CutRoadway(4, false);
  std::vector<Eigen::Vector3f> kept;
  for (const auto& p : c.points) {
    // The wall behind the box (below 1 m, 18-20 m) is not seen.
    if (p.x() < -2.2 && p.z() < 1.0 && p.y() >= 18 && p.y() <= 20) continue;
    kept.push_back(p);
  }
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (double y = 18; y <= 20; y += 0.02) {
    for (double t = 0.0; t < 1.0; t += 0.02) {
      kept.emplace_back(-2.25 + 0.8 + noise(rng), y, 1.0 * t);
      kept.emplace_back(-2.25 + 0.8 * t, y, 1.0 + noise(rng));
    }
  }
  const ProfileResult r = ComputeProfiles(kept, c.design, Eigen::Vector3d::Zero(), {});
  const Section* s = At(r, 19.0);
  ASSERT_NE(s, nullptr);
  EXPECT_LT(s->max_underbreak, 0.03);
  EXPECT_LT(s->coverage, 0.97);
  EXPECT_GT(s->coverage, 0.85);
}

TEST(Profiles, ColoursAndOptions) {
  EXPECT_EQ(DeviationColour(0.0, 0.3, 1.0), (Eigen::Matrix<std::uint8_t, 3, 1>(0, 255, 0)));
  EXPECT_EQ(DeviationColour(0.3, 0.3, 1.0), (Eigen::Matrix<std::uint8_t, 3, 1>(255, 0, 0)));
  EXPECT_EQ(DeviationColour(-0.3, 0.3, 1.0), (Eigen::Matrix<std::uint8_t, 3, 1>(0, 0, 255)));
  EXPECT_EQ(DeviationColour(2.0, 0.3, 1.0), (Eigen::Matrix<std::uint8_t, 3, 1>(160, 160, 160)));
  ProfileOptions bad;
  bad.every = 0.0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("every"), std::string::npos);
}

}  // namespace
}  // namespace headway::survey
