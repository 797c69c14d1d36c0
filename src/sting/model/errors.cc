#include "sting/model/errors.h"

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

}  // namespace sting
