// Where a command's output goes. Run as the program, a command writes its
// JSON and tables to standard output ("-") and its notes, warnings and
// failure to standard error. Run inside another program (the Python module,
// src/python/), a Capture on the running thread takes them instead: the
// "-" outputs as text, the messages, and why a run ended with status 1, so
// that nothing is printed and the caller sees what the program would have
// shown. One capture per thread: calls on several threads run side by side.
#pragma once

#include <string>

namespace sting::cli {

// Why a run whose results are written ends with exit status 1.
enum class Failure {
  kNone,
  kCheck,        // a requested check failed ("check failed: ...")
  kNumerical,    // the numbers could not be computed ("numerical failure: ...")
  kInterrupted,  // Ctrl-C or SIGTERM ("interrupted: ...")
};

struct Capture {
  std::string standard_output;  // what "-" outputs would have written
  std::string messages;         // what standard error would have shown
  Failure failure = Failure::kNone;
  std::string reason;  // the failure's reason, without its heading
  // Whether the messages are printed to standard error as well (a study's
  // progress asked for).
  bool print_messages = false;
};

// Sets the running thread's capture for its lifetime (nested scopes are not
// supported: a defect).
class CaptureScope {
 public:
  explicit CaptureScope(Capture* capture);
  ~CaptureScope();
  CaptureScope(const CaptureScope&) = delete;
  CaptureScope& operator=(const CaptureScope&) = delete;
};

// The running thread's capture, or nullptr when the output is the process's.
Capture* CurrentCapture();

// A line for standard error ("note: ...", "warning: ..."), newline added.
void PrintMessage(const std::string& line);

}  // namespace sting::cli
