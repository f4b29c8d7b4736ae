// The entries of gpsatt paper's tables: the paper's figure, ours, and the verdict between them.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gpsatt::paper {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline  // L1: 190.29 mm a cycle, so 1 mm of phase is 360 / 190.29 deg.
    constexpr double kDegPerMm = 360.0 / 190.293672798;

// One line of a table: the paper's figure (as printed there, and the interval it stands for:
// its rounding, or the range it gives), ours (with the 95 % interval of the mean for a
// campaign), and why they differ where they do.
struct Entry {
  std::string quantity;
  std::string paper;  // as the paper gives it; "—" where it gives none
  double paper_low = kNaN, paper_high = kNaN;
  double paper_value = kNaN;  // the figure itself; NaN for a range
  double ours = kNaN;
  double ci_low = kNaN, ci_high = kNaN;
  int decimals = 3;
  std::string unit;
  std::string why;                      // shown where ours is close or differs
  std::optional<bool> agrees_override;  // a claim rather than a figure
  bool has_paper() const { return !std::isnan(paper_low); }
  // The verdict: "agrees" where ours (a campaign: its 95 % interval of the mean) reaches the
  // interval the paper's figure stands for; "close" where it reaches that interval widened by
  // 5 % of the figure, about two standard deviations of a single 24 h run between seeds (the
  // report gives the campaigns' figure), which is what each of the paper's figures is;
  // "differs" beyond; "" where the paper gives nothing. A claim has its own verdict.
  std::string verdict() const {
    if (agrees_override) return *agrees_override ? "agrees" : "differs";
    if (!has_paper()) return "";
    auto reaches = [&](double lo, double hi) {
      return std::isnan(ci_low) ? ours >= lo && ours <= hi : ci_high >= lo && ci_low <= hi;
    };
    if (reaches(paper_low, paper_high)) return "agrees";
    const double slack = 0.05 * std::max(std::abs(paper_low), std::abs(paper_high));
    return reaches(paper_low - slack, paper_high + slack) ? "close" : "differs";
  }
  // Ours minus the paper's figure; for a range, how far outside it ours lies (0 inside).
  double difference() const {
    if (!has_paper()) return kNaN;
    if (!std::isnan(paper_value)) return ours - paper_value;
    return ours < paper_low ? ours - paper_low : ours > paper_high ? ours - paper_high : 0.0;
  }
};

struct Table {
  std::string title;
  std::string setting;  // what was run, one sentence
  std::vector<Entry> entries;
  std::vector<std::pair<std::string, std::string>> figures;  // caption, path under out
};

// v with `decimals` places ("nan" for NaN).
std::string fixed(double v, int decimals);
// The paper's figure as printed, standing for its rounding interval.
Entry paper_figure(std::string quantity, const std::string& printed, std::string unit,
                   int decimals);
// A range the paper gives, [low, high].
Entry paper_range(std::string quantity, std::string printed, double low, double high,
                  std::string unit, int decimals);
// A figure of ours the paper does not give.
Entry ours_only(std::string quantity, std::string unit, int decimals);
// A JSON file; std::runtime_error if it cannot be read.
nlohmann::json read_json(const std::filesystem::path& p);
// The number at a path of keys, NaN where there is none.
double number(const nlohmann::json& j, std::initializer_list<const char*> path);
// A campaign metric: its mean and the 95 % interval of the mean.
void from_campaign(Entry& e, const nlohmann::json& summary, const std::string& metric);

}  // namespace gpsatt::paper
