#include "sting/io/atomic_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

#include "sting/core/errors.h"

namespace sting {

namespace {

namespace fs = std::filesystem;

// NAME_MAX of the Linux file systems: the longest name of one folder entry.
constexpr std::size_t kNameMax = 255;

OutputError Failure(const std::string& path, const std::string& reason) {
  return OutputError(path + ": cannot write: " + reason);
}

// Where one output goes.
struct Target {
  std::string path;       // as given, for messages
  std::string file;       // the file replaced (links followed) or opened in place
  bool in_place = false;  // a device, FIFO or open descriptor: written, not replaced
  int descriptor = -1;    // the open descriptor named (/dev/stdout: 1)
  bool exists = false;    // the replaced file exists: its permissions are kept
  mode_t mode = 0;
  std::string tmp;
};

// The descriptor N that `p` names as /proc/<this process>/fd/N (what
// /dev/stdout, /dev/stderr and /dev/fd/N lead to), or -1. Such a link's
// target may be no path at all ("pipe:[1234]"), and reopening it needs a
// permission on the pipe that the descriptor itself does not: the
// descriptor is written instead.
int DescriptorOf(const fs::path& p) {
  const std::string name = p.filename().string();
  if (name.empty() || name.size() > 9 || name.find_first_not_of("0123456789") != std::string::npos) return -1;
  std::error_code ec;
  const fs::path folder = fs::canonical(p.parent_path().empty() ? fs::path(".") : p.parent_path(), ec);
  if (ec || folder != fs::path("/proc") / std::to_string(::getpid()) / "fd") return -1;
  return std::stoi(name);
}

Target Resolve(const std::string& path) {
  Target t;
  t.path = path;
  t.file = path;
  // The links of the last component followed to the file that is replaced
  // (links among the folders do not matter to a rename within the folder).
  fs::path p(path);
  for (int hops = 0;; ++hops) {
    if ((t.descriptor = DescriptorOf(p)) >= 0) {
      t.in_place = true;
      return t;
    }
    struct stat l {};
    if (::lstat(p.c_str(), &l) != 0 || !S_ISLNK(l.st_mode)) break;
    if (hops == 40) throw Failure(path, std::strerror(ELOOP));
    std::error_code ec;
    const fs::path link = fs::read_symlink(p, ec);
    if (ec) throw Failure(path, ec.message());
    p = link.is_absolute() ? link : p.parent_path() / link;
  }
  struct stat st {};
  if (::stat(p.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    if (S_ISDIR(st.st_mode)) throw Failure(path, "it is a folder");
    if (S_ISSOCK(st.st_mode)) throw Failure(path, "it is a socket");
    t.in_place = true;  // a character or block device, a FIFO
    return t;
  }
  t.file = p.string();
  if (::stat(t.file.c_str(), &st) == 0) {
    t.exists = true;
    t.mode = st.st_mode & 07777;
  }
  t.tmp = TemporaryPath(t.file);
  return t;
}

// The whole of `content` to `fd`; 0 or the errno of the failure.
int WriteAll(int fd, const std::string& content) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : EIO;
    done += static_cast<std::size_t>(n);
  }
  return 0;
}

// Writes and syncs the temporary; throws OutputError naming the output.
void WriteTemporary(const Target& t, const std::string& content) {
  const int fd = ::open(t.tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw Failure(t.path, std::strerror(errno));
  if (t.exists) (void)::fchmod(fd, t.mode);
  int error = WriteAll(fd, content);
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    ::unlink(t.tmp.c_str());
    throw Failure(t.path, std::strerror(error));
  }
}

void WriteInPlace(const Target& t, const std::string& content) {
  if (t.descriptor >= 0) {
    // After what the program has buffered for it.
    std::cout.flush();
    std::fflush(nullptr);
    if (const int error = WriteAll(t.descriptor, content); error != 0) throw Failure(t.path, std::strerror(error));
    return;
  }
  // A FIFO's open waits for its reader.
  const int fd = ::open(t.file.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) throw Failure(t.path, std::strerror(errno));
  int error = WriteAll(fd, content);
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) throw Failure(t.path, std::strerror(error));
}

void WriteStdout(const std::string& content) {
  std::cout << content;
  std::cout.flush();
  if (!std::cout) throw OutputError("cannot write to standard output");
}

}  // namespace

std::string TemporaryPath(const std::string& path) {
  const fs::path p(path);
  const std::string name = p.filename().string();
  const std::string suffix = ".tmp-" + std::to_string(::getpid());
  if (name.size() + suffix.size() <= kNameMax) return path + suffix;
  // A long name is cut, and its FNV-1a hash keeps two long names that share
  // their beginning apart.
  std::uint64_t hash = 14695981039346656037ull;
  for (const char c : name) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  const std::string tag = fmt::format("~{:016x}", hash);
  return (p.parent_path() / (name.substr(0, kNameMax - suffix.size() - tag.size()) + tag + suffix))
      .string();
}

void CheckWritable(const std::string& path) {
  if (path == "-") return;
  const Target t = Resolve(path);
  if (t.descriptor >= 0) {
    const int flags = ::fcntl(t.descriptor, F_GETFL);
    if (flags < 0) throw Failure(path, std::strerror(errno));
    if ((flags & O_ACCMODE) == O_RDONLY) throw Failure(path, "the descriptor is open for reading only");
    return;
  }
  if (t.in_place) {
    if (::access(t.file.c_str(), W_OK) != 0) throw Failure(path, std::strerror(errno));
    return;
  }
  const std::string name = fs::path(t.file).filename().string();
  if (name.empty() || name == "." || name == "..") throw Failure(path, "it names a folder");
  if (name.size() > kNameMax) throw Failure(path, std::strerror(ENAMETOOLONG));
  fs::path folder = fs::path(t.file).parent_path();
  if (folder.empty()) folder = ".";
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0)
    throw Failure(path, fmt::format("its folder '{}' {}", folder.string(),
                                    errno == ENOENT ? "does not exist" : std::strerror(errno)));
  if (!S_ISDIR(st.st_mode)) throw Failure(path, fmt::format("'{}' is not a folder", folder.string()));
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    throw Failure(path, fmt::format("its folder '{}': {}", folder.string(), std::strerror(errno)));
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  WriteFilesAtomically({{path, content}});
}

void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& outputs) {
  std::vector<Target> targets(outputs.size());
  for (std::size_t i = 0; i < outputs.size(); ++i)
    if (outputs[i].first != "-") targets[i] = Resolve(outputs[i].first);
  std::vector<std::size_t> written;  // temporaries on disk
  auto remove_temporaries = [&](std::size_t from) {
    for (std::size_t j = from; j < written.size(); ++j) ::unlink(targets[written[j]].tmp.c_str());
  };
  try {
    for (std::size_t i = 0; i < outputs.size(); ++i) {
      if (outputs[i].first == "-" || targets[i].in_place) continue;
      WriteTemporary(targets[i], outputs[i].second);
      written.push_back(i);
    }
    for (std::size_t i = 0; i < outputs.size(); ++i)
      if (outputs[i].first != "-" && targets[i].in_place) WriteInPlace(targets[i], outputs[i].second);
  } catch (const OutputError&) {
    remove_temporaries(0);
    throw;
  }
  for (std::size_t k = 0; k < written.size(); ++k) {
    const Target& t = targets[written[k]];
    if (std::rename(t.tmp.c_str(), t.file.c_str()) != 0) {
      const std::string reason = std::strerror(errno);
      remove_temporaries(k);
      throw Failure(t.path, reason);
    }
  }
  for (const auto& [path, content] : outputs)
    if (path == "-") WriteStdout(content);
}

}  // namespace sting
