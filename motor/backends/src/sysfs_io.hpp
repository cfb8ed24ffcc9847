#pragma once
// Reading and writing sysfs attribute files: one short text value per file, written in one
// write() (the kernel parses each write as a whole), errors naming the file and errno.

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>

namespace sigtrack::motor::sysfs {

inline void write_attribute(const std::filesystem::path& path, const std::string& value) {
  // O_TRUNC as the shell's `echo 0 > duty_cycle` does: sysfs ignores it, a plain file (tests)
  // needs it.
  const int fd = ::open(path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0)
    throw std::runtime_error("cannot open " + path.string() +
                             " for writing: " + std::strerror(errno));
  const ssize_t n = ::write(fd, value.data(), value.size());
  const int err = errno;
  ::close(fd);
  if (n != static_cast<ssize_t>(value.size()))
    throw std::runtime_error("cannot write '" + value + "' to " + path.string() + ": " +
                             (n < 0 ? std::strerror(err) : "short write"));
}

// The file's text without trailing whitespace; false (and `error`) when it cannot be read.
inline bool read_attribute(const std::filesystem::path& path, std::string& out,
                           std::string& error) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    error = "cannot open " + path.string() + ": " + std::strerror(errno);
    return false;
  }
  char buf[128];
  const ssize_t n = ::read(fd, buf, sizeof buf);
  const int err = errno;
  ::close(fd);
  if (n < 0) {
    error = "cannot read " + path.string() + ": " + std::strerror(err);
    return false;
  }
  out.assign(buf, static_cast<std::size_t>(n));
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ' || out.back() == '\r'))
    out.pop_back();
  return true;
}

// Writes `index` to `export_file` unless `dir` exists, then waits (udev may still be fixing the
// new files' permissions) until `dir` appears.
inline void export_if_needed(const std::filesystem::path& export_file,
                             const std::filesystem::path& dir, int index, int timeout_ms) {
  if (std::filesystem::exists(dir)) return;
  write_attribute(export_file, std::to_string(index));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (!std::filesystem::exists(dir)) {
    if (std::chrono::steady_clock::now() > deadline)
      throw std::runtime_error("wrote " + std::to_string(index) + " to " + export_file.string() +
                               " but " + dir.string() + " did not appear");
    std::this_thread::sleep_for(std::chrono::milliseconds(5));  // polling sysfs, no event to await
  }
}

}  // namespace sigtrack::motor::sysfs
