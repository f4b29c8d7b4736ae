#include "sim/io/gnuplot.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gpsatt {

// (Appending rather than "'" + s + "'", which trips g++ 12's false -Wrestrict.)
std::string gnuplot_quote(const std::filesystem::path& p) {
  std::string q(1, '\'');
  q.append(p.string());
  q.push_back('\'');
  return q;
}

// Runs gnuplot on a script; the data folder is removed either way.
void run_gnuplot(const std::string& script_text, const std::filesystem::path& data) {
  const std::filesystem::path script = data / "figures.gp";
  std::ofstream(script) << script_text;
  const std::string command =
      "gnuplot " + gnuplot_quote(script) + " 2>" + gnuplot_quote(data / "gnuplot.log");
  const int status = std::system(command.c_str());
  std::string log;
  {
    std::ifstream l(data / "gnuplot.log");
    std::stringstream b;
    b << l.rdbuf();
    log = b.str();
  }
  std::error_code ignored;
  std::filesystem::remove_all(data, ignored);
  if (status != 0) {
    throw std::runtime_error(
        "gnuplot failed (is gnuplot-nox installed? scripts/setup installs it): " + log);
  }
}

}  // namespace gpsatt
