// Error types. Bad input is an exception (InputError) carrying the file, the
// JSON pointer of the offending value and the rule it broke; only cli/main.cc
// and tests catch it. Numerical outcomes are results, not exceptions.
//
// Every error the program means to report derives from Error. A loop that
// keeps going past a failed analysis (an optimiser's evaluation, a study's
// case) catches Error alone: anything else is a defect of the program
// (std::logic_error, a bad optional access, a JSON type error), which is
// never turned into a failed evaluation but ends the run as an internal
// error.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sting {

// Input text as echoed in a message: control characters escaped (a NUL
// would cut the message short, a carriage return or an escape sequence
// would garble the terminal) and, beyond `max_chars` characters, cut to them
// followed by "..." (a 10 MB cell is not worth printing).
std::string EchoInput(std::string_view text, std::size_t max_chars = 80);

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An InputError's message: control characters other than the newline
// escaped as EchoInput does, whole.
class InputError : public Error {
 public:
  // file: the file the value came from ("" for command-line input);
  // pointer: RFC 6901 JSON pointer of the value ("" when the whole file);
  // message: what is wrong, with the offending value in the file's units.
  InputError(std::string file, std::string pointer, std::string message);

  const std::string& file() const { return file_; }
  const std::string& pointer() const { return pointer_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  std::string pointer_;
  std::string message_;
};

// An output file could not be written (bad path, full disk).
class OutputError : public Error {
 public:
  using Error::Error;
};

// A numerical failure that makes a requested result unusable (singular
// flexibility matrix, non-finite value). Reported as such, never as NaN.
class NumericalError : public Error {
 public:
  using Error::Error;
};

// The user interrupted a long run (Ctrl-C): thrown from inside an analysis
// loop once InterruptRequested() is set, caught where the results so far
// can still be kept.
class InterruptedError : public Error {
 public:
  InterruptedError() : Error("interrupted") {}
};

// Set by the command line's SIGINT handler (async-signal-safe: a lock-free
// atomic flag), read by the long loops.
bool InterruptRequested();
void RequestInterrupt();
void ClearInterrupt();

// For its lifetime, a loop that keeps nothing when stopped (the transient)
// throws InterruptedError on this thread once InterruptRequested() is set,
// instead of running to its end: `sting simulate`, in the Python module. On
// other threads it runs to its end and its caller polls between runs
// (optimize, identify and study keep what they have).
class InterruptibleScope {
 public:
  InterruptibleScope();
  ~InterruptibleScope();
  InterruptibleScope(const InterruptibleScope&) = delete;
  InterruptibleScope& operator=(const InterruptibleScope&) = delete;
};
// Whether this thread's loop should stop now (an InterruptibleScope on it and
// an interrupt requested).
bool InterruptedHere();

}  // namespace sting
