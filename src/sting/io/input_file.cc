#include "sting/io/input_file.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "sting/core/errors.h"

namespace sting {

namespace {

struct InMemoryFile {
  std::string path, text;
};
thread_local const InMemoryFile* in_memory_input = nullptr;

}  // namespace

InMemoryInput::InMemoryInput(std::string path, std::string text) {
  if (in_memory_input != nullptr) throw std::logic_error("InMemoryInput: one is already set on this thread");
  in_memory_input = new InMemoryFile{std::move(path), std::move(text)};
}

InMemoryInput::~InMemoryInput() {
  delete in_memory_input;
  in_memory_input = nullptr;
}

std::string ReadInputFile(const std::string& path, std::size_t max_bytes) {
  if (in_memory_input != nullptr && in_memory_input->path == path) return in_memory_input->text;
  const auto too_large = [&] {
    const std::string limit = max_bytes % (std::size_t{1} << 20) == 0
                                  ? fmt::format("{} MiB", max_bytes >> 20)
                                  : fmt::format("{} bytes", max_bytes);
    return InputError(path, "",
                      fmt::format("the file is larger than {}, the limit of an input file", limit));
  };
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, "", "is a folder, not a file");
  // A regular file's size is known at once; anything else (a device, a
  // pipe) is read in chunks until the bound.
  if (std::filesystem::is_regular_file(path, ec)) {
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size > max_bytes) throw too_large();
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file for reading");
  std::string text;
  constexpr std::size_t kChunk = std::size_t{1} << 20;
  std::string chunk(kChunk, '\0');
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(kChunk));
    const auto got = static_cast<std::size_t>(in.gcount());
    if (got > max_bytes - text.size()) throw too_large();
    text.append(chunk, 0, got);
  }
  if (in.bad()) throw InputError(path, "", "cannot read the file");
  return text;
}

}  // namespace sting
