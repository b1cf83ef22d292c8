// OpenBag and BagWriter through libheadway_rosbag.so, loaded on first use: librosbag-storage
// brings some 20 libraries with Python 3.11 (8 ms at every start of a command, of a 30 ms start),
// and only import, `run BAG` and the bag fixture read or write bags.
#include <stdexcept>

#include "headway/core/plugin.hpp"
#include "headway/rosbag1/bag_reader.hpp"
#include "headway/rosbag1/bag_writer.hpp"
#include "plugin_api.hpp"

namespace headway::rosbag1 {
namespace {

// Loaded once (a function-local static); throws on every call if it cannot be.
const BagPluginApi& Plugin() {
  static const core::LoadedPlugin loaded = core::LoadPlugin(
      {"libheadway_rosbag.so", "HEADWAY_ROSBAG_PLUGIN", HEADWAY_ROSBAG_PLUGIN_BUILD_PATH,
       kBagPluginEntryPoint, kBagPluginAbi, "ROS 1 bags"});
  if (loaded.table == nullptr) throw std::runtime_error(loaded.error);
  return *static_cast<const BagPluginApi*>(loaded.table);
}

}  // namespace

std::unique_ptr<io::RecordingReader> OpenBag(const std::filesystem::path& bag) {
  return Plugin().open_bag(bag);
}

struct BagWriter::Impl {
  std::unique_ptr<BagSink> sink;
};

BagWriter::BagWriter(const std::filesystem::path& bag)
    : impl_(std::make_unique<Impl>(Impl{Plugin().create_bag(bag)})) {}

BagWriter::~BagWriter() = default;

void BagWriter::Close() { impl_->sink->Close(); }

void BagWriter::Write(const std::string& topic, const io::RecordedImage& image,
                      const std::string& frame) {
  impl_->sink->Write(topic, image, frame);
}

void BagWriter::Write(const std::string& topic, const io::RecordedCameraInfo& info,
                      const std::string& frame) {
  impl_->sink->Write(topic, info, frame);
}

void BagWriter::Write(const std::string& topic, const core::LaserScan& scan,
                      const std::string& frame) {
  impl_->sink->Write(topic, scan, frame);
}

void BagWriter::Write(const std::string& topic, const io::RecordedOdometry& odometry,
                      const std::string& frame, const std::string& child) {
  impl_->sink->Write(topic, odometry, frame, child);
}

void BagWriter::Write(const std::string& topic,
                      const std::vector<io::RecordedTransform>& transforms) {
  impl_->sink->Write(topic, transforms);
}

}  // namespace headway::rosbag1
