#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "sim/campaign/campaign.hpp"
#include "sim/campaign/definition.hpp"
#include "sim/campaign/final_files.hpp"
#include "sim/campaign/folder_lock.hpp"
#include "sim/io/gnuplot.hpp"
#include "sim/io/input_file.hpp"
#include "sim/io/output_files.hpp"
#include "sim/io/statistics.hpp"
#include "sim/io/yaml_reader.hpp"
#include "sim/scenario/dispersion.hpp"
#include "sim/scenario/scenario_loader.hpp"

namespace gpsatt {

using namespace campaign;

namespace {

// The most values a range axis has (FROM:TO:COUNT, or {from, to, count} in the section).
constexpr std::int64_t kMaxRangeCount = 10000;

struct Axis {
  std::string name;
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> values;  // per point, one per key
  std::vector<std::string> labels;               // per point
};

std::vector<std::string> range_values(double from, double to, std::int64_t count) {
  std::vector<std::string> out;
  for (std::int64_t i = 0; i < count; ++i) {
    const double x =
        count == 1 ? from
                   : from + (to - from) * static_cast<double>(i) / static_cast<double>(count - 1);
    out.push_back(format_double(x));
  }
  return out;
}

Axis axis_from_grid(const std::string& argument) {
  const auto fail = [&](const std::string& why) {
    throw InputError("--grid '" + argument + "': error: " + why);
  };
  const auto equals = argument.find('=');
  if (equals == std::string::npos || equals == 0) fail("expected KEY[+KEY...]=VALUES");
  Axis a;
  std::stringstream keys(argument.substr(0, equals));
  for (std::string k; std::getline(keys, k, '+');) {
    if (k.empty()) fail("an empty key");
    a.keys.push_back(k);
  }
  a.name = a.keys.front();
  const std::string values = argument.substr(equals + 1);
  std::vector<std::string> list;
  if (std::count(values.begin(), values.end(), ':') == 2) {
    double from = 0.0, to = 0.0;
    long long count = 0;
    char extra = 0;
    if (std::sscanf(values.c_str(), "%lf:%lf:%lld%c", &from, &to, &count, &extra) != 3 ||
        count < 1 || count > kMaxRangeCount || !std::isfinite(from) || !std::isfinite(to))
      fail("a range is FROM:TO:COUNT with COUNT from 1 to " + std::to_string(kMaxRangeCount));
    list = range_values(from, to, count);
  } else {
    std::stringstream items(values);
    for (std::string v; std::getline(items, v, ',');) {
      if (v.empty()) fail("an empty value");
      list.push_back(v);
    }
  }
  if (list.empty()) fail("no values");
  for (const auto& v : list) {
    a.values.emplace_back(a.keys.size(), v);
    a.labels.push_back(v);
  }
  return a;
}

// The axes of a document's `sweep:` section. Each node is visited once (the loader refuses an
// alias of a map or list); a value through an alias of a single value is blamed at the key
// that refers to it, with the anchor's line.
std::vector<Axis> axes_from_section(const YAML::Node& document, const SourceMap& sources) {
  std::vector<Axis> axes;
  const YAML::Node section = document["sweep"];
  if (!section.IsDefined() || section.IsNull()) return axes;
  YAML::Mark referrer = key_mark(document, "sweep");
  const auto fail = [&](const std::string& path, const YAML::Node& at, const std::string& why) {
    const SourceMap::Place place = sources.locate_value(path, referrer, at.Mark());
    throw InputError(place.where + ": error: " + path + ": " + why + place.note);
  };
  if (!section.IsSequence()) fail("sweep", section, "expected a list of axes");
  for (std::size_t i = 0; i < section.size(); ++i) {
    const std::string path = "sweep[" + std::to_string(i) + "]";
    const YAML::Node item = section[i];
    referrer = section.Mark();
    if (!item.IsMap()) fail(path, item, "expected a map {keys, values, labels}");
    for (auto it = item.begin(); it != item.end(); ++it) {
      const std::string k = it->first.Scalar();
      if (k == "name" || k == "keys" || k == "values" || k == "labels") continue;
      std::string nearest = "keys";
      for (const char* known : {"name", "keys", "values", "labels"})
        if (edit_distance(k, known) < edit_distance(k, nearest)) nearest = known;
      throw InputError(sources.locate(path + "." + k, it->first.Mark()) + ": error: unknown key '" +
                       k + "' in " + path + "; did you mean '" + nearest +
                       "'? (valid keys: keys, labels, name, values)");
    }
    Axis a;
    referrer = YAML::Mark::null_mark();  // an axis is a map of its own (no alias of one)
    const YAML::Node keys = item["keys"];
    if (!keys.IsDefined()) fail(path, item, "missing required key 'keys' (a list of keys)");
    referrer = key_mark(item, "keys");
    if (keys.IsScalar()) {
      a.keys.push_back(keys.Scalar());
    } else if (keys.IsSequence() && keys.size() > 0) {
      for (std::size_t k = 0; k < keys.size(); ++k) a.keys.push_back(keys[k].Scalar());
    } else {
      fail(path + ".keys", keys, "expected a key or a list of keys");
    }
    a.name = item["name"].IsDefined() ? item["name"].Scalar() : a.keys.front();
    const YAML::Node values = item["values"];
    referrer = YAML::Mark::null_mark();
    if (!values.IsDefined()) fail(path, item, "missing required key 'values'");
    referrer = key_mark(item, "values");
    if (values.IsMap()) {
      MapReader r(values, path + ".values", sources, YAML::Node(YAML::NodeType::Map));
      const double from = r.required_number("from"), to = r.required_number("to");
      const auto count =
          r.integer("count", 2, Bounds::closed(1, static_cast<double>(kMaxRangeCount)));
      r.finish();
      for (const auto& v : range_values(from, to, count)) {
        a.values.emplace_back(a.keys.size(), v);
        a.labels.push_back(v);
      }
    } else if (values.IsSequence() && values.size() > 0) {
      for (std::size_t p = 0; p < values.size(); ++p) {
        const YAML::Node v = values[p];
        if (v.IsScalar()) {
          a.values.emplace_back(a.keys.size(), v.Scalar());
          a.labels.push_back(v.Scalar());
        } else if (v.IsSequence() && v.size() == a.keys.size()) {
          std::vector<std::string> one;
          std::string label;
          for (std::size_t k = 0; k < v.size(); ++k) {
            one.push_back(v[k].Scalar());
            label += (k ? "/" : "") + v[k].Scalar();
          }
          a.values.push_back(one);
          a.labels.push_back(label);
        } else {
          referrer = values.Mark();
          fail(path + ".values", v,
               "each value is a single value or a list of one per key (" +
                   std::to_string(a.keys.size()) + ")");
        }
      }
    } else {
      fail(path + ".values", values, "expected a list of values or {from, to, count}");
    }
    if (item["labels"].IsDefined()) {
      const YAML::Node labels = item["labels"];
      referrer = key_mark(item, "labels");
      if (!labels.IsSequence() || labels.size() != a.values.size())
        fail(path + ".labels", labels,
             "expected one label per value (" + std::to_string(a.values.size()) + ")");
      for (std::size_t p = 0; p < labels.size(); ++p) a.labels[p] = labels[p].Scalar();
    }
    axes.push_back(a);
  }
  return axes;
}

}  // namespace

std::string run_sweep(const SweepOptions& options) {
  const CampaignOptions& base = options.campaign;
  if (base.runs < 1) throw InputError("--runs: error: each point needs at least 1 run");
  const std::string text = read_scenario_file_text(base.scenario_path);
  std::vector<Axis> axes;
  for (const auto& g : options.grid) axes.push_back(axis_from_grid(g));
  std::string name;
  // One master seed for every point (drawn here once if the scenario has none).
  const std::vector<std::string> base_overrides =
      define(base.scenario_path, text, base.overrides).overrides;
  {
    ScenarioDocument doc = parse_scenario_document(text, base.scenario_path, base.overrides);
    if (axes.empty()) axes = axes_from_section(doc.document, doc.sources);
    name = doc.document["name"].IsScalar() ? doc.document["name"].Scalar() : "sweep";
  }
  if (axes.empty())
    throw InputError(base.scenario_path +
                     ": error: nothing to sweep: give --grid KEY=VALUES or a `sweep:` section");
  // The points, the first axis fastest.
  std::size_t points = 1;
  for (const Axis& a : axes) points *= a.values.size();
  const std::filesystem::path folder =
      base.out.empty() ? std::filesystem::path("results") / (name + "-sweep") : base.out;
  std::vector<CampaignOptions> campaigns;
  std::vector<std::vector<std::size_t>> coordinates;
  for (std::size_t p = 0; p < points; ++p) {
    std::vector<std::size_t> at;
    std::size_t rest = p;
    CampaignOptions o = base;
    o.overrides = base_overrides;
    for (const Axis& a : axes) {
      const std::size_t k = rest % a.values.size();
      rest /= a.values.size();
      at.push_back(k);
      for (std::size_t key = 0; key < a.keys.size(); ++key)
        o.overrides.push_back(a.keys[key] + "=" + a.values[k][key]);
    }
    char id[24];
    std::snprintf(id, sizeof id, "%03zu", p);
    o.out = folder / "points" / id;
    // Every point checked before any run: a bad value stops the sweep with nothing run; a
    // point's folder from another sweep (other runs, keys or values) is refused, not reused.
    Definition expected = define(o.scenario_path, text, o.overrides);
    expected.runs = o.runs;
    expected.keep = o.keep;
    if (std::filesystem::exists(o.out / "campaign.json")) {
      const Definition found = read_definition(o.out);
      if (found.to_json() != expected.to_json() || found.scenario_text != expected.scenario_text)
        throw OutputError((o.out).string() +
                          " holds another campaign than this sweep's point (other runs, keys, "
                          "values or scenario): choose another --out");
    }
    campaigns.push_back(o);
    coordinates.push_back(at);
  }
  // A point beyond this grid is another sweep's: completing this one beside it would mix them.
  {
    std::error_code ignored;
    for (const auto& entry : std::filesystem::directory_iterator(folder / "points", ignored)) {
      const std::string id = entry.path().filename().string();
      std::size_t index = 0;
      const auto [end, ec] = std::from_chars(id.data(), id.data() + id.size(), index);
      if (ec != std::errc() || end != id.data() + id.size() || index >= points)
        throw OutputError(entry.path().string() + " is not a point of this sweep's grid (" +
                          std::to_string(points) +
                          " points): the folder holds another sweep; choose another --out");
    }
  }
  OutputFolder output(folder, FolderKind::sweep);
  output.keep();
  const FolderLock lock(folder);  // each point's campaign holds its own as it runs
  std::vector<Json> summaries;
  for (std::size_t p = 0; p < points; ++p) {
    const CampaignOptions& o = campaigns[p];
    if (!std::filesystem::exists(o.out / "summary.json")) {
      const CampaignOutcome outcome = std::filesystem::exists(o.out / "campaign.json")
                                          ? resume_campaign(o.out, o)
                                          : run_campaign(o);
      if (!outcome.complete)
        return "sweep stopped at point " + std::to_string(p) + " of " + std::to_string(points) +
               "; run the same gpsatt sweep command again to complete it\n";
    }
    summaries.push_back(
        Json::parse(read_input_file(o.out / "summary.json", kMaxJsonBytes, "point's summary")));
  }
  // The metrics: each estimator's and the raw attitude's 1σ, and the ratios.
  std::vector<std::string> metrics;
  for (const auto& [k, v] : summaries.front()["metrics"].items())
    if (k.ends_with(".sigma_deg")) metrics.push_back(k);
  std::vector<std::string> ratios;
  for (const auto& [k, v] : summaries.front()["ratio_multipath_over_simple"].items())
    ratios.push_back(k);
  std::string csv = "point";
  for (const Axis& a : axes) {
    csv += ',';
    csv += csv_field(a.name);
  }
  for (const auto& m : metrics) csv += "," + m + ".mean," + m + ".ci95_low," + m + ".ci95_high";
  for (const auto& r : ratios)
    csv += ",ratio_" + r + ",ratio_" + r + ".ci95_low,ratio_" + r + ".ci95_high";
  csv += ",failed\n";
  for (std::size_t p = 0; p < points; ++p) {
    const Json& s = summaries[p];
    csv += std::to_string(p);
    for (std::size_t a = 0; a < axes.size(); ++a) {
      csv += ',';
      csv += csv_field(axes[a].labels[coordinates[p][a]]);
    }
    for (const auto& m : metrics) {
      if (!s["metrics"].contains(m)) {
        csv += ",,,";
        continue;
      }
      const Json& j = s["metrics"][m];
      csv += "," + format_double(j["mean"].get<double>()) + "," +
             format_double(j["ci95_mean"][0].get<double>()) + "," +
             format_double(j["ci95_mean"][1].get<double>());
    }
    for (const auto& r : ratios) {
      if (!s["ratio_multipath_over_simple"].contains(r)) {
        csv += ",,,";
        continue;
      }
      const Json& j = s["ratio_multipath_over_simple"][r];
      csv += "," + format_double(j["ratio"].get<double>()) + "," +
             format_double(j["ci95"][0].get<double>()) + "," +
             format_double(j["ci95"][1].get<double>());
    }
    csv += "," + std::to_string(s["failed"].get<std::int64_t>()) + "\n";
  }
  write_file_atomically(folder, "sweep.csv", csv);

  // Figures against the first axis (its labels where they are not numbers), one line and band
  // per combination of the other axes.
  const Axis& x_axis = axes.front();
  bool numeric = true;
  for (const auto& l : x_axis.labels) {
    char* end = nullptr;
    std::strtod(l.c_str(), &end);
    numeric = numeric && end != l.c_str() && *end == '\0';
  }
  const std::filesystem::path data = folder / ".figures-data";
  std::filesystem::create_directories(data);
  std::ostringstream gp;
  gp << "set terminal pngcairo size 900,560 font 'sans,11' noenhanced\nset grid\n"
     << "set key outside right\nset style fill transparent solid 0.2 noborder\n";
  std::vector<std::string> figures;
  std::size_t series = points / x_axis.values.size();
  const auto plot = [&](const std::string& label, const std::string& file_stem,
                        const std::function<std::array<double, 3>(const Json&)>& value) {
    std::ostringstream cmd;
    for (std::size_t s = 0; s < series; ++s) {
      std::string title;
      for (std::size_t a = 1; a < axes.size(); ++a)
        title += (a > 1 ? ", " : "") + axes[a].name + " " +
                 axes[a].labels[coordinates[s * x_axis.values.size()][a]];
      const std::filesystem::path dat = data / (file_stem + "_" + std::to_string(s) + ".dat");
      std::ofstream f(dat);
      for (std::size_t x = 0; x < x_axis.values.size(); ++x) {
        const std::size_t p = s * x_axis.values.size() + x;
        const auto v = value(summaries[p]);
        f << (numeric ? x_axis.labels[x] : std::to_string(x)) << ' ' << format_double(v[0]) << ' '
          << format_double(v[1]) << ' ' << format_double(v[2]) << '\n';
      }
      cmd << (s ? ", " : "") << gnuplot_quote(dat) << " using 1:3:4 with filledcurves notitle lc "
          << s + 1 << ", " << gnuplot_quote(dat) << " using 1:2 with linespoints lw 2 lc " << s + 1
          << " title '" << (title.empty() ? label : title) << "'";
    }
    const std::filesystem::path png = folder / ("sweep_" + file_stem + ".png");
    gp << "set output " << gnuplot_quote(png) << "\nset title '" << label
       << ": mean over the runs, 95 % interval of the mean'\nset xlabel '" << x_axis.name
       << "'\nset ylabel '" << label << "'\nplot " << cmd.str() << "\n";
    figures.push_back(png.filename().string());
  };
  if (!numeric) {
    gp << "set xtics (";
    for (std::size_t x = 0; x < x_axis.labels.size(); ++x)
      gp << (x ? ", " : "") << "'" << x_axis.labels[x] << "' " << x;
    gp << ")\n";
  }
  for (const auto& m : metrics) {
    std::string stem = m.substr(0, m.size() - std::string(".sigma_deg").size());
    plot(m, stem, [&](const Json& s) -> std::array<double, 3> {
      if (!s["metrics"].contains(m)) return {NAN, NAN, NAN};
      const Json& j = s["metrics"][m];
      return {j["mean"].get<double>(), j["ci95_mean"][0].get<double>(),
              j["ci95_mean"][1].get<double>()};
    });
  }
  for (const auto& r : ratios) {
    plot("ratio multipath/simple, " + r, "ratio_" + r, [&](const Json& s) -> std::array<double, 3> {
      if (!s["ratio_multipath_over_simple"].contains(r)) return {NAN, NAN, NAN};
      const Json& j = s["ratio_multipath_over_simple"][r];
      return {j["ratio"].get<double>(), j["ci95"][0].get<double>(), j["ci95"][1].get<double>()};
    });
  }
  run_gnuplot(gp.str(), data);

  std::ostringstream out;
  out << "sweep '" << name << "': " << points << " points x " << base.runs << " runs\n";
  char row[256];
  std::snprintf(row, sizeof row, "  %-28s", "point");
  out << row;
  for (const auto& r : ratios) {
    std::snprintf(row, sizeof row, " %28s", ("ratio " + r + " [95 %]").c_str());
    out << row;
  }
  out << "\n";
  for (std::size_t p = 0; p < points; ++p) {
    std::string label;
    for (std::size_t a = 0; a < axes.size(); ++a)
      label += (a ? ", " : "") + axes[a].labels[coordinates[p][a]];
    std::snprintf(row, sizeof row, "  %-28s", label.c_str());
    out << row;
    for (const auto& r : ratios) {
      const Json& j = summaries[p]["ratio_multipath_over_simple"][r];
      std::snprintf(row, sizeof row, " %10.4f [%7.4f, %7.4f]", j["ratio"].get<double>(),
                    j["ci95"][0].get<double>(), j["ci95"][1].get<double>());
      out << row;
    }
    out << "\n";
  }
  out << "wrote " << folder.string() << "/: sweep.csv points/";
  for (const auto& f : figures) out << ' ' << f;
  out << "\n";
  return out.str();
}

}  // namespace gpsatt
