#include "sting/io/plot.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "sting/core/errors.h"
#include "sting/core/process.h"
#include "sting/io/atomic_file.h"

namespace sting {
namespace {

std::string GnuplotString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string FindGnuplot() {
  if (const char* env = std::getenv("STING_GNUPLOT"))
    return ::access(env, X_OK) == 0 ? std::string(env) : std::string();
  return FindProgram("gnuplot");
}

PlotOutcome WritePlot(const std::string& directory, const PlotSpec& spec) {
  // Made inside a folder that exists, not with missing parents: a
  // mistyped path is an error, not a new tree of folders.
  std::error_code ec;
  std::filesystem::create_directory(directory, ec);
  if (ec || !std::filesystem::is_directory(directory))
    throw OutputError(directory + ": cannot create the plot folder: " +
                      (ec ? ec.message() : std::string("it is not a folder")));
  const std::filesystem::path base = std::filesystem::path(directory) / spec.name;
  PlotOutcome outcome;

  std::string csv = "series,x,y\n", dat;
  for (std::size_t s = 0; s < spec.series.size(); ++s) {
    const PlotSeries& series = spec.series[s];
    for (std::size_t i = 0; i < series.x.size(); ++i) {
      csv += fmt::format("\"{}\",{:.10g},{:.10g}\n", series.title, series.x[i], series.y[i]);
      // A point that is not a number breaks the line (a blank line).
      dat += std::isfinite(series.x[i]) && std::isfinite(series.y[i])
                 ? fmt::format("{:.10g} {:.10g}\n", series.x[i], series.y[i])
                 : std::string("\n");
    }
    dat += "\n\n";
  }
  WriteFileAtomically(base.string() + ".csv", csv);
  outcome.files.push_back(base.string() + ".csv");

  const std::string gnuplot = FindGnuplot();
  outcome.gnuplot_found = !gnuplot.empty();
  if (!outcome.gnuplot_found) {
    outcome.message = "gnuplot is not installed (Debian package gnuplot-nox): wrote " +
                      base.string() + ".csv only";
    return outcome;
  }
  const std::string data_file = base.string() + ".dat.tmp";
  WriteFileAtomically(data_file, dat);
  std::string plot;
  for (std::size_t s = 0; s < spec.series.size(); ++s) {
    const PlotSeries& series = spec.series[s];
    plot += fmt::format("{}{} index {} using 1:2 with {}{} title {}", s == 0 ? "plot " : ", ",
                        GnuplotString(data_file), s, series.points ? "points pt 7 ps 1.2" : "lines lw 2",
                        series.color > 0 ? fmt::format(" lc {}", series.color) : std::string(),
                        series.title.empty() ? std::string("\"\" notitle") : GnuplotString(series.title));
  }
  // Long legend entries squeeze the plot when they stand to its right.
  std::string key = spec.key;
  if (key == "outside right")
    for (const PlotSeries& series : spec.series)
      if (series.title.size() > 32) key = "below";
  for (const auto& [terminal, extension] :
       {std::pair<std::string, std::string>{"pngcairo size 1000,600 font \"Sans,11\"", "png"},
        {"svg size 1000,600 dynamic", "svg"}}) {
    const std::string target = base.string() + "." + extension;
    const std::string tmp = target + ".tmp";
    std::string script = fmt::format(
        "set terminal {}\nset termoption noenhanced\nset output {}\nset title {}\nset xlabel {}\nset ylabel {}\n"
        "set grid\nset key {}\nset zeroaxis\nset offsets 0, 0, graph 0.05, graph 0.05\n{}\nset output\n",
        terminal, GnuplotString(tmp), GnuplotString(spec.title), GnuplotString(spec.x_label),
        GnuplotString(spec.y_label), key, plot);
    const std::string script_file = base.string() + ".gp.tmp";
    WriteFileAtomically(script_file, script);
    const int status = RunProgram({gnuplot, script_file}, false).status;
    std::remove(script_file.c_str());
    if (status != 0 || !std::filesystem::exists(tmp)) {
      std::remove(tmp.c_str());
      outcome.message = "gnuplot failed to draw " + target;
      continue;
    }
    if (std::rename(tmp.c_str(), target.c_str()) != 0) throw OutputError(target + ": cannot write");
    outcome.files.push_back(target);
  }
  std::remove(data_file.c_str());
  return outcome;
}

}  // namespace sting
