// sting._sting: the native part of the Python module (src/python/sting/).
// It runs a command line in this process through the program's own parser
// and commands (cli/run.h), with a Capture (cli/session.h) on the worker
// thread, so that a call prints nothing and returns what the program would
// have written to standard output ("--json -") and standard error, and why
// it ended. The Python side (__init__.py) builds the command line from
// keywords and turns the outcome into a dict or an exception.
//
// A call runs on a thread of its own with the GIL released, so that calls
// from several Python threads run side by side; the calling thread waits
// and, every 50 ms, lets Python see its signals (Python runs them on its
// main thread only): on Ctrl-C (a pending KeyboardInterrupt) it sets the
// interrupt flag that the long runs poll (sting/core/errors.h), waits for
// the run to stop and keep what it has, and says so (the Python side raises
// sting.Interrupted, a KeyboardInterrupt); another exception from a signal
// handler stops the run too and is raised as it was.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <future>
#include <optional>
#include <string>
#include <vector>

#include "run.h"
#include "session.h"
#include "sting/core/errors.h"
#include "sting/core/version.h"
#include "sting/io/input_file.h"

namespace py = pybind11;

namespace {

// What a run ended with: its exit status and captured output, or the error
// that stopped it (`kind`: "input", "numerical", "usage", "internal").
struct Outcome {
  int status = 0;
  std::string failure;  // "", "check", "numerical", "interrupted"
  std::string reason, standard_output, messages;
  std::string kind, file, pointer, message;
};

const char* FailureName(sting::cli::Failure f) {
  switch (f) {
    case sting::cli::Failure::kCheck:
      return "check";
    case sting::cli::Failure::kNumerical:
      return "numerical";
    case sting::cli::Failure::kInterrupted:
      return "interrupted";
    case sting::cli::Failure::kNone:
      break;
  }
  return "";
}

Outcome RunCaptured(const std::vector<std::string>& args, bool print_messages,
                    const std::optional<std::pair<std::string, std::string>>& in_memory) {
  Outcome out;
  sting::cli::Capture capture;
  capture.print_messages = print_messages;
  const sting::cli::CaptureScope scope(&capture);
  std::optional<sting::InMemoryInput> memory;
  if (in_memory) memory.emplace(in_memory->first, in_memory->second);
  try {
    out.status = sting::cli::RunCommandLine(args);
  } catch (const sting::InterruptedError&) {
    out.status = 1;
    out.failure = "interrupted";
    out.reason = "interrupted";
  } catch (const sting::InputError& e) {
    out.kind = "input";
    out.file = e.file();
    out.pointer = e.pointer();
    out.message = e.message();
    out.reason = e.what();
  } catch (const sting::OutputError& e) {
    out.kind = "input";
    out.message = out.reason = e.what();
  } catch (const sting::NumericalError& e) {
    out.kind = "numerical";
    out.message = out.reason = e.what();
  } catch (const CLI::ParseError& e) {
    out.kind = "usage";
    out.message = out.reason = e.what();
  } catch (const std::exception& e) {
    out.kind = "internal";
    out.message = out.reason = e.what();
  }
  if (out.kind.empty() && out.failure.empty()) {
    out.failure = FailureName(capture.failure);
    if (!out.failure.empty()) out.reason = capture.reason;
  }
  out.standard_output = std::move(capture.standard_output);
  out.messages = std::move(capture.messages);
  return out;
}

// The calls running now: the interrupt flag is one for the process, cleared
// only by a call that starts when no other runs (a Ctrl-C meant for a
// running call is not lost to a call that starts after it).
std::atomic<int> active_calls{0};

py::dict Run(const std::vector<std::string>& args, bool print_messages,
             std::optional<std::pair<std::string, std::string>> in_memory) {
  Outcome out;
  bool interrupted = false;
  // An exception other than KeyboardInterrupt raised by a Python signal
  // handler (SIGALRM's TimeoutError, ...): the run stops, and it is raised.
  PyObject *type = nullptr, *value = nullptr, *traceback = nullptr;
  {
    py::gil_scoped_release release;
    if (active_calls.fetch_add(1) == 0) sting::ClearInterrupt();
    std::future<Outcome> run = std::async(std::launch::async, [&] {
      return RunCaptured(args, print_messages, in_memory);
    });
    while (run.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() == 0) continue;
      // A second Ctrl-C while the run winds down is the same request.
      if (PyErr_ExceptionMatches(PyExc_KeyboardInterrupt) || type != nullptr) {
        PyErr_Clear();
        interrupted = interrupted || type == nullptr;
      } else {
        PyErr_Fetch(&type, &value, &traceback);
      }
      sting::RequestInterrupt();
    }
    out = run.get();
    active_calls.fetch_sub(1);
  }
  if (type != nullptr) {
    PyErr_Restore(type, value, traceback);
    throw py::error_already_set();
  }
  py::dict d;
  d["interrupted"] = interrupted;
  // Bytes: a message may echo input that is not UTF-8 (the Python side
  // decodes, replacing what is not).
  d["status"] = out.status;
  d["failure"] = out.failure;
  d["reason"] = py::bytes(out.reason);
  d["stdout"] = py::bytes(out.standard_output);
  d["messages"] = py::bytes(out.messages);
  d["kind"] = out.kind;
  d["file"] = py::bytes(out.file);
  d["pointer"] = py::bytes(out.pointer);
  d["message"] = py::bytes(out.message);
  return d;
}

// Sets the interrupt flag: every call running stops as on Ctrl-C (a call
// made from a thread other than Python's main one sees no signal).
void Interrupt() { sting::RequestInterrupt(); }

py::list Options(const std::string& command) {
  py::list list;
  for (const sting::cli::OptionInfo& o : sting::cli::OptionsOf(command))
    list.append(py::make_tuple(o.name, o.flag, o.repeatable));
  return list;
}

}  // namespace

PYBIND11_MODULE(_sting, m) {
  m.doc() = "The native part of the sting module: a command line run in this process.";
  m.def("run", &Run, py::arg("args"), py::arg("print_messages") = false, py::arg("in_memory") = py::none(),
        "Runs a command line (without the program's name); returns its outcome as a dict.");
  m.def("interrupt", &Interrupt, "Stops every call running, as Ctrl-C does.");
  m.def("options", &Options, py::arg("command"),
        "The options of a command: (name, is a flag, may repeat) for each.");
  m.attr("version") = std::string(sting::ProgramVersion());
  m.attr("commit") = std::string(sting::ProgramCommit());
}
