#include "sting/model/errors.h"

#include <atomic>

namespace sting {
namespace {
std::string Compose(const std::string& file, const std::string& pointer,
                    const std::string& message) {
  std::string text;
  if (!file.empty()) text += file + ": ";
  if (!pointer.empty()) text += pointer + ": ";
  return text + message;
}
}  // namespace

InputError::InputError(std::string file, std::string pointer,
                       std::string message)
    : std::runtime_error(Compose(file, pointer, message)),
      file_(std::move(file)),
      pointer_(std::move(pointer)),
      message_(std::move(message)) {}

namespace {
std::atomic<bool> interrupt_flag{false};
static_assert(std::atomic<bool>::is_always_lock_free);
}  // namespace

bool InterruptRequested() { return interrupt_flag.load(std::memory_order_relaxed); }
void RequestInterrupt() { interrupt_flag.store(true, std::memory_order_relaxed); }
void ClearInterrupt() { interrupt_flag.store(false, std::memory_order_relaxed); }

}  // namespace sting
