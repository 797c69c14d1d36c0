// Line plots through gnuplot (a Debian package): every plot writes its data
// as CSV (series,x,y), then, when gnuplot is on the PATH, a PNG and an SVG
// beside it. Text is drawn as written (no enhanced-text markup: theta_1 is
// not a subscript), axis labels read "name [unit]". Without gnuplot the CSV is still written and the outcome says
// so. Each file is written atomically.
#pragma once

#include <string>
#include <vector>

namespace sting {

struct PlotSeries {
  std::string title;
  std::vector<double> x, y;  // a NaN point breaks the line
  bool points = false;  // markers only (lumped stations) instead of a line
  // gnuplot's line colour index (1, 2, ...): series that belong together
  // (a mode's line and its lumped points) share one; 0 takes the next.
  int color = 0;
};

struct PlotSpec {
  std::string name;  // file stem: DIR/name.csv, .png, .svg
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  std::string key = "outside right";  // gnuplot's legend placement
};

struct PlotOutcome {
  bool gnuplot_found = false;
  std::vector<std::string> files;  // written
  std::string message;             // why no picture, if none
};

// Creates `directory` if needed (in a folder that exists). Throws OutputError if a file cannot be
// written; a gnuplot failure is reported in the outcome, not thrown.
PlotOutcome WritePlot(const std::string& directory, const PlotSpec& spec);

// The gnuplot executable on the PATH, or "" (STING_GNUPLOT overrides).
std::string FindGnuplot();

}  // namespace sting
