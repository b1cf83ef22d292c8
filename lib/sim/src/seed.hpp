#pragma once
// Seeds of independent random streams: one per (run seed, item index, stream), so that an item's
// noise does not depend on how many items came before it or on thread scheduling.

#include <cstdint>
#include <random>

namespace headway::sim::internal {

inline std::uint64_t StreamSeed(std::uint64_t seed, std::uint64_t index, std::uint64_t stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(index), static_cast<std::uint32_t>(stream)};
  std::uint32_t out[2];
  seq.generate(out, out + 2);
  return (static_cast<std::uint64_t>(out[0]) << 32) | out[1];
}

}  // namespace headway::sim::internal
