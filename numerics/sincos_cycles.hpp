// sin and cos of an angle given in cycles: sin(2π f), cos(2π f).
//
// The carrier phase of a reflection is naturally a number of cycles. C23's sinpi/cospi would
// serve, but glibc 2.36 (Debian 12) has neither, and std::sin/std::cos of 2π f cost about
// 20 ns each, the largest part of the physical multipath model (a GPS epoch evaluates some 35
// phasors) and of the receiver software's reflector model (its prediction each epoch, its
// fits' bases; glibc's sincos also saves and restores the rounding mode). Reducing in cycles is
// exact (f minus an integer or a quarter is exact in binary), which leaves |x| ≤ π/4 for two short
// Taylor polynomials: the first omitted terms, x¹⁷/17! and x¹⁸/18!, are below 5e-17, so the result
// is within a few ulp of the exact value (the test checks 4e-16 against std::sin and std::cos).
#pragma once

#include <cmath>
#include <cstddef>

namespace gpsatt {

struct SinCos {
  double sin = 0.0;
  double cos = 1.0;
};

// The reduction and the two polynomials: sin and cos of the remainder x, and the quarters
// (an integer in [−2, 2]) that turn them.
struct SinCosReduced {
  double sin, cos, quarters;
};
inline SinCosReduced sincos_cycles_reduced(double cycles) {
  // The fraction f ∈ [−½, ½], its nearest quarter q and the remainder g ∈ [−⅛, ⅛] cycles.
  const double f = cycles - std::nearbyint(cycles);
  const double quarters = std::nearbyint(4.0 * f);
  const double x = 6.283185307179586 * (f - 0.25 * quarters);
  const double x2 = x * x;
  // sin x = x Σ (−x²)ᵏ/(2k+1)! to x¹⁵ and cos x = Σ (−x²)ᵏ/(2k)! to x¹⁶, by Horner.
  constexpr double sin_terms[] = {
      1.0,          -1.0 / 6,        1.0 / 120,        -1.0 / 5040,
      1.0 / 362880, -1.0 / 39916800, 1.0 / 6227020800, -1.0 / 1307674368000};
  constexpr double cos_terms[] = {1.0,
                                  -1.0 / 2,
                                  1.0 / 24,
                                  -1.0 / 720,
                                  1.0 / 40320,
                                  -1.0 / 3628800,
                                  1.0 / 479001600,
                                  -1.0 / 87178291200,
                                  1.0 / 20922789888000};
  double s = sin_terms[7], c = cos_terms[8];
  for (int k = 6; k >= 0; --k) s = s * x2 + sin_terms[k];
  for (int k = 7; k >= 0; --k) c = c * x2 + cos_terms[k];
  return {s * x, c, quarters};
}

inline SinCos sincos_cycles(double cycles) {
  const auto [s, c, quarters] = sincos_cycles_reduced(cycles);
  // Turn by the quarters: q ≡ 0, 1, 2, 3 (mod 4) maps (s, c) to (s, c), (c, −s), (−s, −c),
  // (−c, s).
  switch (static_cast<int>(quarters) & 3) {
    case 0:
      return {s, c};
    case 1:
      return {c, -s};
    case 2:
      return {-s, -c};
    default:
      return {-c, s};
  }
}

// The same for n angles at once: the turn by selections, each a single comparison (q is −2 …
// 2: odd where |q| = 1, the sine negated for q ∈ {−2, −1, 2}, where |q − ½| > 1, the cosine for
// q ∈ {−2, 1, 2}, where |q + ½| > 1), so that the loop vectorises; the same operations as above
// in every lane, so the same bits. A caller compiled for wider vectors (target_clones) gets
// them by inlining it.
inline void sincos_cycles(const double* __restrict cycles, double* __restrict sin_out,
                          double* __restrict cos_out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const auto [s, c, quarters] = sincos_cycles_reduced(cycles[i]);
    const bool odd = std::fabs(quarters) == 1.0;
    const double a = odd ? c : s;
    const double b = odd ? s : c;
    sin_out[i] = std::fabs(quarters - 0.5) > 1.0 ? -a : a;
    cos_out[i] = std::fabs(quarters + 0.5) > 1.0 ? -b : b;
  }
}

}  // namespace gpsatt
