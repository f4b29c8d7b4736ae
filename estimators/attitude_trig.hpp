// cos θ and sin θ of the last attitude asked for, kept.
//
// The software takes them several times an epoch at the same θ: the LS solution's final
// residuals, the ambiguity checks after it (slips, new fixes), and in the next epoch the jump
// check and the first Newton step, both at the attitude the epoch before ended with. Kept,
// they are computed once (a glibc sincos is some 20 ns, and it saves and restores the rounding
// mode); the angle is compared bit for bit, so the values are those of computing them anew.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

#include "numerics/sincos_cycles.hpp"  // SinCos

namespace gpsatt {

class AttitudeTrig {
 public:
  SinCos operator()(double theta) {
    const auto bits = std::bit_cast<std::uint64_t>(theta);
    if (!known_ || bits != bits_) {
      known_ = true;
      bits_ = bits;
      value_ = {std::sin(theta), std::cos(theta)};
    }
    return value_;
  }

 private:
  bool known_ = false;
  std::uint64_t bits_ = 0;
  SinCos value_;
};

}  // namespace gpsatt
