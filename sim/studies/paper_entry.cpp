#include "sim/studies/paper_entry.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "sim/io/input_file.hpp"

namespace gpsatt::paper {

std::string fixed(double v, int decimals) {
  if (std::isnan(v)) return "nan";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

Entry paper_figure(std::string quantity, const std::string& printed, std::string unit,
                   int decimals) {
  Entry e;
  e.quantity = std::move(quantity);
  e.paper = printed;
  const double v = std::stod(printed);
  const auto dot = printed.find('.');
  const int places = dot == std::string::npos ? 0 : static_cast<int>(printed.size() - dot - 1);
  const double half = 0.5 * std::pow(10.0, -places);
  e.paper_low = v - half;
  e.paper_high = v + half;
  e.paper_value = v;
  e.unit = std::move(unit);
  e.decimals = decimals;
  return e;
}

Entry paper_range(std::string quantity, std::string printed, double low, double high,
                  std::string unit, int decimals) {
  Entry e;
  e.quantity = std::move(quantity);
  e.paper = std::move(printed);
  e.paper_low = low;
  e.paper_high = high;
  e.unit = std::move(unit);
  e.decimals = decimals;
  return e;
}

Entry ours_only(std::string quantity, std::string unit, int decimals) {
  Entry e;
  e.quantity = std::move(quantity);
  e.paper = "—";
  e.unit = std::move(unit);
  e.decimals = decimals;
  return e;
}

nlohmann::json read_json(const std::filesystem::path& p) {
  check_input_file(p, kMaxJsonBytes, "JSON file");
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  return nlohmann::json::parse(in);
}

double number(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const nlohmann::json* at = &j;
  for (const char* k : path) {
    if (!at->is_object() || !at->contains(k)) return kNaN;
    at = &(*at)[k];
  }
  return at->is_number() ? at->get<double>() : kNaN;
}

void from_campaign(Entry& e, const nlohmann::json& summary, const std::string& metric) {
  const auto& m = summary["metrics"][metric];
  e.ours = m["mean"].get<double>();
  e.ci_low = m["ci95_mean"][0].get<double>();
  e.ci_high = m["ci95_mean"][1].get<double>();
}

}  // namespace gpsatt::paper
