// Independent random streams, one per (scenario seed, run index, source name).
//
// Each stochastic source owns its stream, so adding a source never changes the draws of the
// others, and a run is reproduced by its seed alone whatever the thread or process count.
#pragma once

#include <cstdint>
#include <random>
#include <string_view>

namespace gpsatt {

struct StreamKey {
  std::uint64_t seed = 0;
  std::uint64_t run_index = 0;
};

// Seed of the stream for `source`: SplitMix64 finalisers over the seed, the run index and a
// 64-bit FNV-1a hash of the name (a fixed, documented mix, independent of std::hash).
std::uint64_t derive_stream_seed(StreamKey key, std::string_view source);

class RandomStream {
 public:
  RandomStream(StreamKey key, std::string_view source);

  // Standard normal draw. std::normal_distribution is implementation-defined across
  // standard libraries, but fixed for one build, which is what bit-for-bit replay needs.
  double normal() { return normal_(engine_); }
  // Uniform on [0, 1).
  double uniform() { return uniform_(engine_); }

 private:
  std::mt19937_64 engine_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

}  // namespace gpsatt
