#include "ird/io/text_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace ird {

namespace {
std::string read_file(const std::string& path, const std::string& expected, std::uint64_t max_bytes, bool text_only) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (fs::is_directory(status)) throw InputError(path + ": is a directory, expected " + expected);
  const std::string too_long = path + ": more than " + std::to_string(max_bytes) + " bytes, the most an input may have";
  std::uintmax_t size = 0;
  if (fs::is_regular_file(status)) {
    size = fs::file_size(path, ec);
    if (!ec && size > max_bytes) throw InputError(too_long);
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path + ": cannot open file for reading: " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  std::string text;
  if (!ec && size > 0) text.reserve(size);
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw InputError(path + ": cannot read: " + std::strerror(errno));
    }
    if (got == 0) return text;
    const auto n = static_cast<std::size_t>(got);
    if (const void* nul = text_only ? std::memchr(buffer, '\0', n) : nullptr)
      throw InputError(path + ": a NUL byte at byte " +
                       std::to_string(text.size() + static_cast<std::size_t>(static_cast<const char*>(nul) - buffer)) +
                       ", expected " + expected + " (text)");
    if (text.size() + n > max_bytes) throw InputError(too_long);
    text.append(buffer, n);
  }
}
}  // namespace

std::string read_text_file(const std::string& path, const std::string& expected, std::uint64_t max_bytes) {
  return read_file(path, expected, max_bytes, true);
}

std::string read_binary_file(const std::string& path, const std::string& expected, std::uint64_t max_bytes) {
  return read_file(path, expected, max_bytes, false);
}

}  // namespace ird
