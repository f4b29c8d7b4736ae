// Constants of the GPS interface specification (IS-GPS-200) and WGS-84.
#pragma once

namespace gpsatt {

inline constexpr double kGpsMu = 3.986005e14;                  // m³/s², IS-GPS-200 value
inline constexpr double kEarthRotationRate = 7.2921151467e-5;  // rad/s, Ω̇e
inline constexpr double kSecondsPerWeek = 604800.0;
inline constexpr double kWgs84A = 6378137.0;  // m
inline constexpr double kWgs84F = 1.0 / 298.257223563;

}  // namespace gpsatt
