#include "sting/core/errors.h"

#include <fmt/format.h>

#include <atomic>

namespace sting {
namespace {

// Appends c, a control character (and DEL) as a C-style escape.
void AppendEscaped(std::string* out, char c) {
  switch (c) {
    case '\0': *out += "\\0"; return;
    case '\t': *out += "\\t"; return;
    case '\n': *out += "\\n"; return;
    case '\r': *out += "\\r"; return;
    default: *out += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
  }
}

bool IsControl(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u < 0x20 || u == 0x7f;
}

// Every control character but the newline escaped.
std::string EscapeControls(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (IsControl(c) && c != '\n')
      AppendEscaped(&out, c);
    else
      out += c;
  }
  return out;
}

std::string Compose(const std::string& file, const std::string& pointer,
                    const std::string& message) {
  std::string text;
  if (!file.empty()) text += file + ": ";
  if (!pointer.empty()) text += pointer + ": ";
  return EscapeControls(text + message);
}

}  // namespace

std::string EchoInput(std::string_view text, std::size_t max_chars) {
  std::string out;
  std::size_t chars = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    // Count characters, not bytes: a UTF-8 continuation byte (10xxxxxx)
    // belongs to the character before it.
    const bool continuation = (static_cast<unsigned char>(c) & 0xC0) == 0x80;
    if (!continuation && chars++ == max_chars) {
      out += "...";
      return out;
    }
    if (IsControl(c))
      AppendEscaped(&out, c);
    else
      out += c;
  }
  return out;
}

InputError::InputError(std::string file, std::string pointer,
                       std::string message)
    : Error(Compose(file, pointer, message)),
      file_(std::move(file)),
      pointer_(std::move(pointer)),
      message_(EscapeControls(message)) {}

namespace {
std::atomic<bool> interrupt_flag{false};
static_assert(std::atomic<bool>::is_always_lock_free);
}  // namespace

bool InterruptRequested() { return interrupt_flag.load(std::memory_order_relaxed); }
void RequestInterrupt() { interrupt_flag.store(true, std::memory_order_relaxed); }
void ClearInterrupt() { interrupt_flag.store(false, std::memory_order_relaxed); }

namespace {
thread_local int interruptible_depth = 0;
}  // namespace

InterruptibleScope::InterruptibleScope() { ++interruptible_depth; }
InterruptibleScope::~InterruptibleScope() { --interruptible_depth; }
bool InterruptedHere() { return interruptible_depth > 0 && InterruptRequested(); }

}  // namespace sting
