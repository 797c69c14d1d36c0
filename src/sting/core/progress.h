// Progress of a long run on standard error: `sting simulate` (simulated time
// and steps), `optimize` (evaluations, objective, worst violation) and
// `identify` (starts, evaluations, residual). A command that wants it opens a
// ProgressScope; the loops call ReportProgress, which costs one relaxed
// atomic load when no scope is open, so the analyses pay nothing for it when
// run from a study, a test or the Python module without progress.
//
// One scope per process (the program's command line runs one command); the
// loops may call from any thread. On a terminal the line is redrawn in place
// at most five times a second; into a log a line is written after 1 s and
// then every 10 s.
#pragma once

#include <functional>
#include <string>

namespace sting {

class ProgressScope {
 public:
  // `label` starts every line ("simulate", "optimize", ...). `terminal`:
  // redraw one line in place (standard error is a terminal).
  ProgressScope(std::string label, bool terminal);
  // Ends the line drawn in place.
  ~ProgressScope();
  ProgressScope(const ProgressScope&) = delete;
  ProgressScope& operator=(const ProgressScope&) = delete;
};

// Whether a ProgressScope is open.
bool ProgressWanted();

// Prints `line()` after the scope's label when the scope is `source`'s (a
// transient inside an optimisation reports nothing) and the last line is
// old enough; `line` is called only then. On a terminal the line is cut to
// its width.
void ReportProgress(const char* source, const std::function<std::string()>& line);

}  // namespace sting
