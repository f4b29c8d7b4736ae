#include "models/multipath.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "models/data_file.hpp"
#include "models/gps/almanac.hpp"

namespace gpsatt {

PlaneAtAntennas plane_at_antennas(const PlaneReflector& plane, const Eigen::Vector3d& antenna_1,
                                  const Eigen::Vector3d& antenna_2) {
  PlaneAtAntennas at;
  at.axis_v = plane.normal.cross(plane.axis_u);
  for (std::size_t a = 0; a < 2; ++a) {
    const Eigen::Vector3d offset = (a == 0 ? antenna_1 : antenna_2) - plane.center;
    at.height[a] = offset.dot(plane.normal);
    at.along_u[a] = offset.dot(plane.axis_u);
    at.along_v[a] = offset.dot(at.axis_v);
  }
  return at;
}

std::array<ReflectedRay, 2> plane_reflections(const PlaneReflector& plane,
                                              const PlaneAtAntennas& at, const Eigen::Vector3d& s) {
  std::array<ReflectedRay, 2> rays{};
  const double ns = plane.normal.dot(s);
  if (ns <= 0.0) return rays;
  // What does not depend on the antenna: the arrival direction and its parts along the axes.
  const Eigen::Vector3d arrival = s - 2.0 * ns * plane.normal;
  const double arrival_u = arrival.dot(plane.axis_u), arrival_v = arrival.dot(at.axis_v);
  for (std::size_t a = 0; a < 2; ++a) {
    const double height = at.height[a];
    if (height <= 0.0) continue;
    // The specular point, offset + (h / n·s) s_r from the centre, within the rectangle: its
    // coordinates along u and v times n·s (> 0), so without a division. (Rounded otherwise than
    // the division, the decision can differ within a few ulp of an edge; the runs compared
    // file for file gave the same bytes.)
    if (std::abs(at.along_u[a] * ns + height * arrival_u) > plane.half_u_m * ns ||
        std::abs(at.along_v[a] * ns + height * arrival_v) > plane.half_v_m * ns) {
      continue;
    }
    rays[a].exists = true;
    rays[a].extra_path_m = 2.0 * height * ns;
    rays[a].arrival = arrival;
  }
  return rays;
}

ReflectedRay plane_reflection(const PlaneReflector& plane, const Eigen::Vector3d& antenna,
                              const Eigen::Vector3d& s) {
  return plane_reflections(plane, plane_at_antennas(plane, antenna, antenna), s)[0];
}

PointAtAntenna point_at_antenna(const PointScatterer& point, const Eigen::Vector3d& antenna) {
  PointAtAntenna at;
  at.to_point = point.position - antenna;
  at.distance = at.to_point.norm();
  if (!(at.distance <= 0.0)) at.arrival = at.to_point / at.distance;
  return at;
}

ReflectedRay point_scattering(const PointAtAntenna& at, const Eigen::Vector3d& s) {
  ReflectedRay ray;
  if (at.distance <= 0.0) return ray;
  ray.exists = true;
  ray.extra_path_m = at.distance - at.to_point.dot(s);
  ray.arrival = at.arrival;
  return ray;
}

ReflectedRay point_scattering(const PointScatterer& point, const Eigen::Vector3d& antenna,
                              const Eigen::Vector3d& s) {
  return point_scattering(point_at_antenna(point, antenna), s);
}

double RecordedStream::at(double t) const {
  double ts = t * time_scale;
  const double span = t_s.back() - t_s.front();
  if (wrap && span > 0.0) {
    ts = t_s.front() + std::fmod(ts - t_s.front(), span);
    if (ts < t_s.front()) ts += span;
  }
  if (ts <= t_s.front()) return error_rad.front();
  if (ts >= t_s.back()) return error_rad.back();
  const auto upper = std::upper_bound(t_s.begin(), t_s.end(), ts);
  const std::size_t i = static_cast<std::size_t>(upper - t_s.begin());
  const double w = (ts - t_s[i - 1]) / (t_s[i] - t_s[i - 1]);
  return error_rad[i - 1] + w * (error_rad[i] - error_rad[i - 1]);
}

RecordedStream parse_recorded_stream(const std::string& text, const std::string& origin,
                                     double time_scale, bool wrap) {
  RecordedStream stream;
  stream.path = origin;
  stream.time_scale = time_scale;
  stream.wrap = wrap;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  const auto fail = [&](const std::string& why) {
    throw DataFileError(origin + ":" + std::to_string(number) + ": error: " + why);
  };
  const auto parse = [&](std::string field, const char* what) {
    while (!field.empty() && (field.back() == '\r' || field.back() == ' ')) field.pop_back();
    while (!field.empty() && field.front() == ' ') field.erase(0, 1);
    double v = 0.0;
    const auto r = std::from_chars(field.data(), field.data() + field.size(), v);
    if (r.ec != std::errc() || r.ptr != field.data() + field.size() || field.empty()) {
      fail(std::string(what) + ": expected a number, got '" + field + "'");
    }
    if (!std::isfinite(v)) fail(std::string(what) + ": not a finite number");
    return v;
  };
  constexpr double deg = 3.14159265358979323846 / 180.0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line == "\r") continue;
    if (number == 1) {
      if (line.rfind("t_s,error_deg", 0) != 0) fail("the header must be 't_s,error_deg'");
      continue;
    }
    const auto comma = line.find(',');
    if (comma == std::string::npos) fail("expected 't_s,error_deg'");
    const double t = parse(line.substr(0, comma), "t_s");
    const double e = parse(line.substr(comma + 1), "error_deg");
    if (!stream.t_s.empty() && t <= stream.t_s.back()) fail("times must increase");
    stream.t_s.push_back(t);
    stream.error_rad.push_back(e * deg);
  }
  if (stream.t_s.size() < 2) fail("at least two samples are needed");
  return stream;
}

RecordedStream read_recorded_stream(const std::string& path, double time_scale, bool wrap) {
  return parse_recorded_stream(read_data_file(path, 256 * kMiB, "recorded error stream"), path,
                               time_scale, wrap);
}

}  // namespace gpsatt
