#include "headway/io/map_server.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "headway/io/error.hpp"
#include "test_helpers.hpp"

namespace headway::io {
namespace {

using testing::TempDir;
using testing::WriteText;

TEST(MapServer, OccupancyRoundTripAsMapSaver) {
  TempDir dir;
  core::OccupancyGrid grid(4, 3, 0.05, {-1.0, 2.0}, core::kUnknownOccupancy);
  grid.at(0, 0) = 0;
  grid.at(1, 0) = 100;
  grid.at(2, 2) = 70;  // occupied
  grid.at(3, 2) = 10;  // free
  grid.at(3, 1) = 40;  // uncertain: unknown
  WriteOccupancyMap(dir / "grid.yaml", grid);
  // First image row is the top of the map (largest y): cell (0, 0) is bottom-left.
  const cv::Mat img = cv::imread((dir / "grid.pgm").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(img.rows, 3);
  EXPECT_EQ(img.at<unsigned char>(2, 0), 254);
  EXPECT_EQ(img.at<unsigned char>(2, 1), 0);
  EXPECT_EQ(img.at<unsigned char>(0, 2), 0);
  EXPECT_EQ(img.at<unsigned char>(1, 3), 205);
  const auto back = ReadOccupancyMap(dir / "grid.yaml");
  EXPECT_EQ(back.width(), 4);
  EXPECT_DOUBLE_EQ(back.origin().x(), -1.0);
  EXPECT_DOUBLE_EQ(back.resolution(), 0.05);
  EXPECT_EQ(back.at(0, 0), 0);
  EXPECT_EQ(back.at(1, 0), 100);
  EXPECT_EQ(back.at(2, 2), 100);
  EXPECT_EQ(back.at(3, 2), 0);
  EXPECT_EQ(back.at(3, 1), core::kUnknownOccupancy);
  EXPECT_EQ(back.at(2, 0), core::kUnknownOccupancy);  // 205 -> p = 0.19608 > 0.196
}

TEST(MapServer, ThresholdsAsDocumented) {
  TempDir dir;
  cv::Mat img(1, 5, CV_8UC1);
  // p = (255 - v) / 255: 0 -> 1.0, 89 -> 0.651 (occupied), 90 -> 0.647 (unknown),
  // 206 -> 0.192 (free), 205 -> 0.196.. (unknown)
  const unsigned char values[] = {0, 89, 90, 206, 205};
  for (int i = 0; i < 5; ++i) img.at<unsigned char>(0, i) = values[i];
  cv::imwrite((dir / "m.pgm").string(), img);
  WriteText(dir / "m.yaml",
            "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const auto grid = ReadOccupancyMap(dir / "m.yaml");
  EXPECT_EQ(grid.at(0, 0), 100);
  EXPECT_EQ(grid.at(1, 0), 100);
  EXPECT_EQ(grid.at(2, 0), core::kUnknownOccupancy);
  EXPECT_EQ(grid.at(3, 0), 0);
  EXPECT_EQ(grid.at(4, 0), core::kUnknownOccupancy);
  WriteText(dir / "n.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\n");
  EXPECT_EQ(ReadOccupancyMap(dir / "n.yaml").at(0, 0), 0);  // negated: black is free
}

TEST(MapServer, CostMapRawRoundTrip) {
  TempDir dir;
  core::CostGrid grid(3, 2, 0.1, {0.5, 0.5}, 0);
  grid.at(0, 0) = 254;
  grid.at(1, 0) = 253;
  grid.at(2, 1) = 255;
  grid.at(1, 1) = 17;
  WriteCostMap(dir / "costmap.yaml", grid);
  const auto back = ReadCostMap(dir / "costmap.yaml");
  EXPECT_EQ(back.data(), grid.data());
  EXPECT_THROW(ReadCostMap([&] {
                 core::OccupancyGrid g(1, 1, 0.1, {0, 0}, 0);
                 WriteOccupancyMap(dir / "g.yaml", g);
                 return dir / "g.yaml";
               }()),
               DataError);  // not raw
}

TEST(MapServer, BadInput) {
  TempDir dir;
  WriteText(dir / "a.yaml", "image: none.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  EXPECT_THROW(ReadOccupancyMap(dir / "a.yaml"), DataError);  // missing image
  WriteText(dir / "x.pgm", "P5\n10 10\n255\n\x01\x02");
  WriteText(dir / "b.yaml", "image: x.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  EXPECT_THROW(ReadOccupancyMap(dir / "b.yaml"), DataError);  // truncated image
  WriteText(dir / "c.yaml", "image: x.pgm\nresolution: -1\norigin: [0, 0, 0]\n");
  EXPECT_THROW(ReadMapMetadata(dir / "c.yaml"), DataError);
  WriteText(dir / "d.yaml", "image: x.pgm\nresolution: 0.1\norigin: [0, 0]\n");
  EXPECT_THROW(ReadMapMetadata(dir / "d.yaml"), DataError);
  WriteText(dir / "e.yaml", "image: x.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nmode: fancy\n");
  EXPECT_THROW(ReadMapMetadata(dir / "e.yaml"), DataError);
  WriteText(dir / "f.yaml", "image: x.pgm\nresolution: 0.1\norigin: [0, 0, 0]\ncolour: 1\n");
  testing::ExpectErrorContaining<DataError>([&] { ReadMapMetadata(dir / "f.yaml"); },
                                            "f.yaml:4: unknown key 'colour'");
}

}  // namespace
}  // namespace headway::io
