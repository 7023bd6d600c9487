#include "sagmill/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "sagmill/io/error.hpp"

namespace sagmill::io {
namespace {

std::string errno_text() {
  return std::strerror(errno);
}

// The size ceilings of the readers protect against hostile files, but a real input may
// outgrow one; the environment (trusted, docs/security.md) can raise them, never lower.
std::size_t raised_limit(std::size_t max_bytes) {
  const char* env = std::getenv(kMaxInputBytesVariable);
  if (env == nullptr || *env == '\0') return max_bytes;
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(env, &end, 10);
  if (errno != 0 || end == env || *end != '\0' || env[0] == '-') {
    throw InputError(std::string(kMaxInputBytesVariable) + "='" + env +
                     "': not a number of bytes (a positive integer)");
  }
  return std::max<std::size_t>(max_bytes, static_cast<std::size_t>(v));
}

std::filesystem::path temporary_sibling(const std::filesystem::path& path) {
  std::random_device rd;
  std::ostringstream name;
  name << '.' << path.filename().string() << ".tmp." << ::getpid() << '.' << std::hex << rd();
  return path.parent_path() / name.str();
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  if (path.empty()) throw std::runtime_error("write_file_atomically: empty path");
  // Every failure names the file the caller meant (not only its temporary) and the reason.
  const auto fail = [&path](const std::string& why) {
    throw std::runtime_error("cannot write " + path.string() + ": " + why);
  };
  const auto parent = path.parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec) fail("cannot create its folder " + parent.string() + ": " + ec.message());
  }
  const auto tmp = temporary_sibling(path);

  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create the temporary file " + tmp.string() + ": " + errno_text());
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = errno_text();
      ::close(fd);
      ::unlink(tmp.c_str());
      fail(why + " (the file is left as it was)");
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string why = errno_text();
    ::unlink(tmp.c_str());
    fail("cannot flush it to disk: " + why + " (the file is left as it was)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = errno_text();
    ::unlink(tmp.c_str());
    fail("cannot rename " + tmp.string() + " over it: " + why);
  }
  // Make the rename itself durable: a crash right after must not lose the file.
  const std::string dir = parent.empty() ? std::string(".") : parent.string();
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

std::string read_file(const std::filesystem::path& path, std::size_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (std::filesystem::is_directory(status)) {
    throw InputError(path.string() + ": is a directory, not a file");
  }
  if (!std::filesystem::exists(status)) throw InputError(path.string() + ": no such file");
  if (!std::filesystem::is_regular_file(status)) {
    throw InputError(path.string() + ": not a regular file");
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path.string() + ": cannot read size: " + ec.message());
  const std::size_t limit = raised_limit(max_bytes);
  if (size > limit) {
    throw InputError(path.string() + ": file is " + std::to_string(size) +
                     " bytes, more than the " + std::to_string(limit) +
                     " bytes this reader accepts (a limit on untrusted input; raise it with "
                     "the environment variable " +
                     kMaxInputBytesVariable + "=BYTES, docs/security.md)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open for reading");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (!in && !in.eof()) throw InputError(path.string() + ": read failed");
  return text;
}

}  // namespace sagmill::io
