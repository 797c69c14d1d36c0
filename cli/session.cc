#include "session.h"

#include <cstdio>
#include <stdexcept>

namespace sting::cli {
namespace {

thread_local Capture* thread_capture = nullptr;

}  // namespace

CaptureScope::CaptureScope(Capture* capture) {
  if (thread_capture != nullptr) throw std::logic_error("CaptureScope: a capture is already set on this thread");
  thread_capture = capture;
}

CaptureScope::~CaptureScope() { thread_capture = nullptr; }

Capture* CurrentCapture() { return thread_capture; }

void PrintMessage(const std::string& line) {
  if (thread_capture != nullptr) {
    thread_capture->messages += line + "\n";
    if (!thread_capture->print_messages) return;
  }
  std::fputs((line + "\n").c_str(), stderr);
}

}  // namespace sting::cli
