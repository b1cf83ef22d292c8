#pragma once
// A sequence folder's frames served to the stages (core::RgbdFrames): images read from their
// files on each call, or depth images kept decoded for the stages after the first (DepthCache).

#include <cstddef>
#include <filesystem>
#include <map>
#include <mutex>
#include <vector>

#include "headway/core/large_page_allocator.hpp"
#include "headway/core/rgbd_frames.hpp"
#include "headway/io/sequence.hpp"

namespace headway::io {

// Decoded depth images shared by the stages of one process (`headway run`: extract, odometry,
// loopclose and octree each read every depth image; a 16-bit PNG takes about 3 ms to decode,
// ten times what copying it takes). Holds images up to `budget_bytes` and then keeps what it
// has: the stages read the frames in order, so over a sequence longer than the budget the
// first frames stay, which serves as many reads as any policy can. Keyed by file name; results
// are those of decoding the file. Safe to use from several threads.
class DepthCache {
 public:
  explicit DepthCache(std::size_t budget_bytes) : budget_(budget_bytes) {}
  // True and the image when `file` is held.
  bool Find(const std::filesystem::path& file, core::DepthImage& out) const;
  // Keeps a copy when it fits in the budget.
  void Offer(const std::filesystem::path& file, const core::DepthImage& image);
  std::size_t bytes() const;
  std::size_t hits() const;

 private:
  // An image held: its size and where its pixels are.
  struct Held {
    int width = 0, height = 0;
    const std::uint16_t* pixels = nullptr;
    std::size_t count = 0;
  };
  // The pixels, copied into chunks of at least 64 MB on huge pages (core::LargePageAllocator),
  // never reallocated. Held in the malloc heap, hundreds of MB of images kept while the stage
  // frees its other buffers made the heap grow under them: every frame's ORB pyramid and depth
  // maps landed on fresh 4 kB pages, a fault each (the simulated sweep's extract: 117 000).
  using Chunk = core::LargeVector<std::uint16_t>;
  std::size_t budget_;
  mutable std::mutex mutex_;
  std::vector<Chunk> chunks_;
  std::map<std::filesystem::path, Held> images_;
  std::size_t bytes_ = 0;
  mutable std::size_t hits_ = 0;
};

class SequenceFrames : public core::RgbdFrames {
 public:
  // `sequence` and `cache` (optional) must outlive this.
  explicit SequenceFrames(const Sequence& sequence, DepthCache* cache = nullptr)
      : sequence_(sequence), cache_(cache) {}

  std::size_t size() const override { return sequence_.frames.size(); }
  double Stamp(std::size_t i) const override { return sequence_.frames.at(i).rgb_stamp; }
  // DataError "cannot read the colour image" / "cannot read the depth image" for a missing,
  // truncated or corrupt file, "depth must be a 16-bit single-channel image" for another type.
  core::GrayImage Gray(std::size_t i) const override;
  core::ColorImage Color(std::size_t i) const override;
  core::DepthImage Depth(std::size_t i) const override;
  std::filesystem::path ColorName(std::size_t i) const override {
    return sequence_.frames.at(i).rgb;
  }
  std::filesystem::path DepthName(std::size_t i) const override {
    return sequence_.frames.at(i).depth;
  }

 private:
  const Sequence& sequence_;
  DepthCache* cache_;
};

}  // namespace headway::io
