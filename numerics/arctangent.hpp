// atan2(y, x) over arrays, branch-free so that the loop vectorises, within an ulp of glibc's.
//
// glibc's atan2 (glibc 2.36: within an ulp, not always correctly rounded) takes some 12 ns a
// call on this project's machine, with the rounding mode saved and restored each time; the
// reflector model takes one per corrected satellite and epoch, a twentieth of the receiver
// software's epoch with it on. SLEEF (libsleef-dev) has vector ones, but its deterministic
// (cinz) scalar variant takes 37 ns and its vector variants need the caller compiled for each
// vector width. This is the classic argument reduction of fdlibm's atan (Sun's freely
// distributable libm, which glibc and the BSDs descend from): the ratio
// t = min(|x|, |y|) / max(|x|, |y|) ∈ [0, 1] is reduced to |t'| ≤ 7/16 around atan(½) or
// atan(1) (hi + lo in two parts) and atan(t') taken from fdlibm's polynomial in t'² of degree
// 11, then turned to the octant as fdlibm's atan2 does. The test checks it against atan2l on
// 400,000 points: at most 1.3 ulp from the exact value, and within an ulp of glibc's.
#pragma once

#include <cmath>
#include <cstddef>

namespace gpsatt {

// atan2(y, x); x = −0 is taken as +0 (atan2(±0, −0) gives ±0, not ±π); NaN where either is
// NaN and where both are infinite (atan2 gives an odd multiple of π/4 there).
inline double arctangent2(double y, double x) {
  constexpr double atan_half_hi = 4.63647609000806093515e-01;
  constexpr double atan_half_lo = 2.26987774529616870924e-17;
  constexpr double quarter_pi_hi = 7.85398163397448278999e-01;
  constexpr double quarter_pi_lo = 3.06161699786838301793e-17;
  constexpr double half_pi_hi = 1.57079632679489655800e+00;
  constexpr double half_pi_lo = 6.12323399573676603587e-17;
  constexpr double pi_hi = 3.14159265358979311600e+00;
  constexpr double pi_lo = 1.22464679914735317720e-16;
  // Above 2¹⁰⁰⁰ both are scaled by 2⁻⁸ (exactly), so that 16 num and num + den stay finite.
  const double ax0 = std::fabs(x), ay0 = std::fabs(y);
  const double scale = (ax0 > 0x1p1000 || ay0 > 0x1p1000) ? 0x1p-8 : 1.0;
  const double ax = scale * ax0, ay = scale * ay0;
  const bool swap = ay > ax;
  const double num = swap ? ax : ay;
  const double den = swap ? ay : (ax == 0.0 ? 1.0 : ax);  // 0 / 0 taken as 0; NaN kept
  // The interval of t = num / den without dividing: [0, 7/16), [7/16, 11/16) or [11/16, 1].
  const bool low = 16.0 * num < 7.0 * den;
  const bool middle = !low && 16.0 * num < 11.0 * den;
  // t itself, (2t − 1) / (2 + t) around atan(½), (t − 1) / (t + 1) around atan(1).
  const double top = low ? num : (middle ? 2.0 * num - den : num - den);
  const double bottom = low ? den : (middle ? 2.0 * den + num : num + den);
  const double t = top / bottom;
  const double hi = low ? 0.0 : (middle ? atan_half_hi : quarter_pi_hi);
  const double lo = low ? 0.0 : (middle ? atan_half_lo : quarter_pi_lo);
  const double z = t * t, w = z * z;
  const double odd =
      z * (3.33333333333329318027e-01 +
           w * (1.42857142725034663711e-01 +
                w * (9.09088713343650656196e-02 +
                     w * (6.66107313738753120669e-02 +
                          w * (4.97687799461593236017e-02 + w * 1.62858201153657823623e-02)))));
  const double even =
      w * (-1.99999999998764832476e-01 +
           w * (-1.11111104054623557880e-01 +
                w * (-7.69187620504482999495e-02 +
                     w * (-5.83357013379057348645e-02 + w * -3.65315727442169155270e-02))));
  // hi + atan(t) = hi − ((t (odd + even) − lo) − t); with hi = lo = 0 it is t − t (odd + even).
  double a = hi - ((t * (odd + even) - lo) - t);
  a = swap ? half_pi_hi - (a - half_pi_lo) : a;
  a = x < 0.0 ? pi_hi - (a - pi_lo) : a;
  return std::copysign(a, y);
}

// The same for n pairs; a caller compiled for wider vectors (target_clones) gets them by
// inlining it, the same operations in every lane, so the same bits.
inline void arctangent2(const double* __restrict y, const double* __restrict x,
                        double* __restrict out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = arctangent2(y[i], x[i]);
}

}  // namespace gpsatt
