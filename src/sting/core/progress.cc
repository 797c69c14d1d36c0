#include "sting/core/progress.h"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <utility>

#include <sys/ioctl.h>

namespace sting {
namespace {

using Clock = std::chrono::steady_clock;

struct ProgressState {
  std::mutex mutex;
  std::string label;
  bool terminal = false;
  bool line_open = false;  // a line drawn in place without its newline
  Clock::time_point last;
};

std::atomic<bool> wanted{false};

ProgressState& State() {
  static ProgressState state;
  return state;
}

}  // namespace

ProgressScope::ProgressScope(std::string label, bool terminal) {
  ProgressState& s = State();
  std::lock_guard<std::mutex> lock(s.mutex);
  s.label = std::move(label);
  s.terminal = terminal;
  s.line_open = false;
  // A log's first line comes after 1 s (then every 10 s): a run that ends
  // at once prints nothing there.
  s.last = Clock::now() - (terminal ? std::chrono::milliseconds(0) : std::chrono::milliseconds(9000));
  wanted.store(true, std::memory_order_relaxed);
}

ProgressScope::~ProgressScope() {
  wanted.store(false, std::memory_order_relaxed);
  ProgressState& s = State();
  std::lock_guard<std::mutex> lock(s.mutex);
  if (s.line_open) std::fputc('\n', stderr);
  s.line_open = false;
  std::fflush(stderr);
}

bool ProgressWanted() { return wanted.load(std::memory_order_relaxed); }

void ReportProgress(const char* source, const std::function<std::string()>& line) {
  if (!ProgressWanted()) return;
  ProgressState& s = State();
  const Clock::time_point now = Clock::now();
  std::unique_lock<std::mutex> lock(s.mutex, std::try_to_lock);
  // Another thread is printing: this report is not needed.
  if (!lock.owns_lock()) return;
  const auto interval = s.terminal ? std::chrono::milliseconds(200) : std::chrono::milliseconds(10000);
  if (s.label != source) return;
  if (now - s.last < interval) return;
  s.last = now;
  std::string text = line();
  if (s.terminal) {
    winsize size{};
    const std::size_t room = ::ioctl(2, TIOCGWINSZ, &size) == 0 && size.ws_col > 0 ? size.ws_col : 80;
    if (s.label.size() + 2 + text.size() + 1 > room)
      text.resize(room > s.label.size() + 3 ? room - s.label.size() - 3 : 0);
    // "\r" and the erase-to-end-of-line code redraw the line in place.
    fmt::print(stderr, "\r{}: {}\x1b[K", s.label, text);
    s.line_open = true;
  } else {
    fmt::print(stderr, "{}: {}\n", s.label, text);
  }
  std::fflush(stderr);
}

}  // namespace sting
