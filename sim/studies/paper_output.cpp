#include "sim/studies/paper_output.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "sim/campaign/campaign.hpp"
#include "sim/engine/run.hpp"
#include "sim/io/csv_table.hpp"
#include "sim/io/output_files.hpp"
#include "sim/io/yaml_reader.hpp"
#include "sim/scenario/scenario_loader.hpp"
#include "sim/studies/identify.hpp"
#include "sim/studies/lut.hpp"
#include "sim/studies/report.hpp"

namespace gpsatt::paper {

namespace {

std::string ours_text(const Entry& e) {
  std::string s = fixed(e.ours, e.decimals);
  if (!std::isnan(e.ci_low))
    s += " [" + fixed(e.ci_low, e.decimals) + ", " + fixed(e.ci_high, e.decimals) + "]";
  return s;
}

std::string difference_text(const Entry& e) {
  if (!e.has_paper()) return "";
  const double d = e.difference();
  if (std::isnan(e.paper_value) && d == 0.0) return "inside";
  // Appended rather than ("+" + ...), which trips g++ 12's false -Wrestrict.
  std::string s(d >= 0 ? "+" : "");
  s += fixed(d, e.decimals);
  if (!std::isnan(e.paper_value) && e.paper_value != 0.0 && e.unit != "%") {
    const double percent = 100.0 * d / e.paper_value;
    s += std::abs(percent) < 0.5
             ? " (0 %)"
             : " (" + std::string(percent > 0 ? "+" : "-") + fixed(std::abs(percent), 0) + " %)";
  }
  return s;
}

std::string label(const Entry& e) {
  return e.unit.empty() ? e.quantity : e.quantity + " (" + e.unit + ")";
}

// A table's rows as shown (quantity, paper, ours, difference, status) and its notes: one per
// distinct reason, where ours differs.
struct Shown {
  std::vector<std::array<std::string, 5>> rows;
  std::vector<std::string> notes;
};

Shown shown(const Table& t) {
  Shown s;
  for (const Entry& e : t.entries) {
    std::string status = e.verdict();
    if ((status == "close" || status == "differs") && !e.why.empty()) {
      if (std::find(s.notes.begin(), s.notes.end(), e.why) == s.notes.end())
        s.notes.push_back(e.why);
      status += ", note " + std::to_string(std::find(s.notes.begin(), s.notes.end(), e.why) -
                                           s.notes.begin() + 1);
    }
    s.rows.push_back({label(e), e.paper, ours_text(e), difference_text(e), status});
  }
  return s;
}

// Width as shown: UTF-8 continuation bytes take no column.
std::size_t shown_width(const std::string& s) {
  std::size_t n = 0;
  for (const unsigned char c : s) n += (c & 0xC0) != 0x80 ? 1 : 0;
  return n;
}

}  // namespace

std::string text_tables(const std::vector<Table>& tables) {
  std::ostringstream o;
  for (const Table& t : tables) {
    const Shown s = shown(t);
    std::array<std::size_t, 5> width{0, 9, 4, 12, 0};
    for (const auto& r : s.rows)
      for (std::size_t c = 0; c < 5; ++c) width[c] = std::max(width[c], shown_width(r[c]));
    auto line = [&](const std::array<std::string, 5>& r) {
      o << " ";
      for (std::size_t c = 0; c < 5; ++c) {
        o << ' ' << r[c];
        if (c + 1 < 5) o << std::string(width[c] - shown_width(r[c]) + 1, ' ');
      }
      o << "\n";
    };
    o << "\n" << t.title << "\n";
    line({"", "the paper", "ours", "ours − paper", ""});
    for (const auto& r : s.rows) line(r);
    for (std::size_t n = 0; n < s.notes.size(); ++n)
      o << "  note " << n + 1 << ": " << s.notes[n] << "\n";
  }
  return o.str();
}

namespace {

// How much one run's 1σ error scatters between seeds (std over mean, the filters' and the raw
// error's, both campaigns): what each of the paper's single-run figures carries.
std::pair<double, double> run_scatter_percent(const std::filesystem::path& out) {
  double lo = 1e300, hi = 0.0;
  for (const char* variant : {"kinematic", "dynamical"}) {
    const auto s = read_json(out / variant / "summary.json");
    for (const char* m : {"raw.sigma_deg", "simple_kf.sigma_deg", "multipath_kf.sigma_deg"}) {
      const double r =
          100.0 * s["metrics"][m]["std"].get<double>() / s["metrics"][m]["mean"].get<double>();
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    }
  }
  return {lo, hi};
}

}  // namespace

std::string markdown(const std::vector<Table>& tables, const PaperOptions& o, double wall_s) {
  const auto [scatter_lo, scatter_hi] = run_scatter_percent(o.out);
  std::ostringstream m;
  m << "# The paper reproduced\n\n"
    << "Pasetti & Giulicchi, *Experimental results on three multipath compensation techniques "
       "for GPS-based attitude determination*, against gpsatt "
    << GPSATT_VERSION << ": `gpsatt paper --runs " << o.runs
    << (o.duration_s > 0 ? " --duration-s " + format_double(o.duration_s) : std::string())
    << (o.seed.empty() ? std::string() : " --seed " + o.seed) << "`, " << fixed(wall_s, 0)
    << " s wall time.\n\n"
    << "Each table gives the paper's figure, ours and the difference: ours minus the paper's "
       "figure, or, for a range, how far outside it ours lies. Ours **agrees** where it (for a "
       "campaign, its 95 % interval of the mean) reaches the interval the paper's figure stands "
       "for: its rounding, or the range it gives. It is **close** where it reaches that "
       "interval widened by 5 % of the figure: each of the paper's figures is one 24 h run, "
       "and one run scatters between seeds by "
    << fixed(scatter_lo, 1) << " to " << fixed(scatter_hi, 1)
    << " % (1σ) here, from the campaigns. Beyond that it "
       "**differs**. Where it is close or differs, a note says why. A claim (the inertia rows) "
       "agrees where the point's interval reaches the +10 % point's. Every folder named below "
       "is beside this file, with each run's `scenario.yaml` (a campaign's `campaign.json`), "
       "which reproduces it.\n";
  for (const Table& t : tables) {
    const Shown s = shown(t);
    m << "\n## " << t.title << "\n\n"
      << t.setting << "\n\n"
      << "| | the paper | ours | ours − paper | |\n|---|---|---|---|---|\n";
    for (const auto& r : s.rows)
      m << "| " << r[0] << " | " << r[1] << " | " << r[2] << " | " << r[3] << " | " << r[4]
        << " |\n";
    if (!s.notes.empty()) m << "\n";
    for (std::size_t n = 0; n < s.notes.size(); ++n) m << n + 1 << ". " << s.notes[n] << "\n";
    for (const auto& [caption, path] : t.figures)
      m << "\n![" << caption << "](" << path << ")\n\n*" << caption << "* (`" << path << "`)\n";
  }
  return m.str();
}

nlohmann::ordered_json json_tables(const std::vector<Table>& tables, const PaperOptions& o) {
  nlohmann::ordered_json j;
  j["schema"] = "gpsatt.paper.v1";
  j["gpsatt_version"] = GPSATT_VERSION;
  j["runs"] = o.runs;
  j["duration_s"] = o.duration_s > 0 ? nlohmann::ordered_json(o.duration_s) : nullptr;
  auto number_or_null = [](double v) {
    return std::isnan(v) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(v);
  };
  for (const Table& t : tables) {
    nlohmann::ordered_json jt;
    jt["title"] = t.title;
    for (const Entry& e : t.entries) {
      nlohmann::ordered_json je;
      je["quantity"] = e.quantity;
      je["unit"] = e.unit;
      je["paper"] = e.paper;
      je["paper_interval"] = {number_or_null(e.paper_low), number_or_null(e.paper_high)};
      je["ours"] = e.ours;  // a NaN would be written as null: the test then fails on it
      je["ci95"] = {number_or_null(e.ci_low), number_or_null(e.ci_high)};
      je["verdict"] = e.verdict();
      if (e.verdict() == "close" || e.verdict() == "differs") je["why"] = e.why;
      jt["entries"].push_back(je);
    }
    jt["figures"] = nlohmann::ordered_json::array();
    for (const auto& [caption, path] : t.figures)
      jt["figures"].push_back({{"caption", caption}, {"path", path}});
    j["tables"].push_back(jt);
  }
  return j;
}

}  // namespace gpsatt::paper
