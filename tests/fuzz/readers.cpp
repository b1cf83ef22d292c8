// libFuzzer harness for one of Headway's readers, chosen at compile time by HEADWAY_FUZZ_READER
// (see tests/fuzz/CMakeLists.txt). The input is written to a file and read; a DataError (or any
// std::exception naming the problem) is the expected answer to bad input, anything else — a
// crash, a sanitizer report, a hang — is a bug.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "headway/io/config.hpp"
#include "headway/io/feature_io.hpp"
#include "headway/io/g2o.hpp"
#include "headway/io/image_io.hpp"
#include "headway/io/laser_io.hpp"
#include "headway/io/map_server.hpp"
#include "headway/io/roadway_io.hpp"
#include "headway/io/sequence.hpp"
#include "headway/io/trajectory_io.hpp"
#include "pcd_direct.hpp"

namespace fs = std::filesystem;
using namespace headway;

namespace {

fs::path Scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("headway_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

void Write(const fs::path& file, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

// A section-per-stage config read as the stages read theirs.
struct AnyOptions {
  double a = 0;
  int b = 0;
  bool c = false;
  std::string d;
  std::vector<double> e;
};
template <typename Io>
void Fields(Io& io, AnyOptions& o) {
  io.Section("stage");
  io.Field("a", o.a);
  io.Field("b", o.b);
  io.Field("c", o.c);
  io.Field("d", o.d);
  io.Field("e", o.e);
  io.EndSection();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string reader = HEADWAY_FUZZ_READER;
  try {
    if (reader == "tum") {
      Write(Scratch() / "t.txt", data, size);
      io::ReadTumTrajectory(Scratch() / "t.txt");
    } else if (reader == "imagelist") {
      Write(Scratch() / "rgb.txt", data, size);
      io::ReadImageList(Scratch() / "rgb.txt");
    } else if (reader == "g2o") {
      Write(Scratch() / "g.g2o", data, size);
      if (io::DetectG2oDimension(Scratch() / "g.g2o") == io::G2oDimension::k2D) {
        io::ReadPoseGraph2(Scratch() / "g.g2o");
      } else {
        io::ReadPoseGraph3(Scratch() / "g.g2o");
      }
    } else if (reader == "carmen") {
      Write(Scratch() / "l.log", data, size);
      io::ReadCarmenLog(Scratch() / "l.log");
    } else if (reader == "lasertxt") {
      Write(Scratch() / "laser.txt", data, size);
      io::ReadLaserTxt(Scratch() / "laser.txt");
    } else if (reader == "features") {
      Write(Scratch() / "f.hwf", data, size);
      io::ReadFeatures(Scratch() / "f.hwf");
    } else if (reader == "matches") {
      Write(Scratch() / "m.hwm", data, size);
      io::ReadMatches(Scratch() / "m.hwm");
    } else if (reader == "mapyaml") {
      // The YAML half of a map_server pair, with a small valid PGM beside it.
      static const bool pgm = [] {
        std::ofstream out(Scratch() / "map.pgm", std::ios::binary);
        out << "P5\n4 3\n255\n";
        for (int i = 0; i < 12; ++i) out.put(static_cast<char>(i * 20));
        return true;
      }();
      (void)pgm;
      Write(Scratch() / "map.yaml", data, size);
      io::ReadOccupancyMap(Scratch() / "map.yaml");
    } else if (reader == "pgm") {
      static const bool yaml = [] {
        std::ofstream out(Scratch() / "p.yaml");
        out << "image: p.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
               "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n";
        return true;
      }();
      (void)yaml;
      Write(Scratch() / "p.pgm", data, size);
      io::ReadOccupancyMap(Scratch() / "p.yaml");
    } else if (reader == "image") {
      Write(Scratch() / "image", data, size);
      for (const auto mode :
           {io::ImageMode::kGray, io::ImageMode::kColor, io::ImageMode::kUnchanged}) {
        io::ReadImage(Scratch() / "image", mode);
      }
    } else if (reader == "pcd") {
      // Headway's own PCD layout (lib/io/src/pcd_direct.hpp), decoded in memory, and the check
      // of what may go to PCL's reader (which is not Headway's to fuzz).
      const std::string_view bytes(reinterpret_cast<const char*>(data), size);
      (void)io::internal::DecodeOwnPcd(bytes);
      (void)io::internal::PlausiblePcd(bytes);
    } else if (reader == "camera") {
      Write(Scratch() / "camera.yaml", data, size);
      io::ReadCameraYaml(Scratch() / "camera.yaml");
    } else if (reader == "obstacles") {
      Write(Scratch() / "obstacles.yaml", data, size);
      io::ReadObstacles(Scratch() / "obstacles.yaml");
    } else if (reader == "config") {
      Write(Scratch() / "c.yaml", data, size);
      AnyOptions o;
      io::ConfigReader r(Scratch() / "c.yaml");
      Fields(r, o);
      r.Finish();
    }
  } catch (const std::exception&) {
    // The reader refused the input with a message: the expected outcome.
  }
  return 0;
}
