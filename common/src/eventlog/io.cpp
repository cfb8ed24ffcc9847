// Files and memory under the event-log readers and writers.

#include <fcntl.h>
#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <utility>

#include "detail.hpp"

namespace sigtrack::eventlog::detail {
namespace {

std::runtime_error io_error(const std::string& what, const std::string& path, int err) {
  return std::runtime_error(what + " '" + path + "': " + std::strerror(err));
}

}  // namespace

// ---------------------------------------------------------------- OutputFile

OutputFile::OutputFile(std::string path, std::size_t buffer_bytes)
    : path_(std::move(path)), buffer_bytes_(buffer_bytes) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw io_error("cannot create event log", path_, errno);
}

OutputFile::~OutputFile() {
  try {
    close();
  } catch (const std::exception&) {
    // A destructor cannot report; close() explicitly to see write errors.
  }
}

std::string& OutputFile::buffer() {
  check_usable();
  return buffer_;
}

void OutputFile::record_appended() {
  if (buffer_.size() >= buffer_bytes_) write_out();
}

void OutputFile::flush() {
  check_usable();
  write_out();
}

void OutputFile::close() {
  if (fd_ < 0) return;
  std::optional<std::runtime_error> error;
  if (!failed_) {
    try {
      write_out();
    } catch (const std::runtime_error& e) {
      error = e;
    }
  }
  if (::close(fd_) != 0 && !error) error = io_error("cannot close event log", path_, errno);
  fd_ = -1;
  if (error) throw *error;
}

void OutputFile::check_usable() const {
  if (fd_ < 0) throw std::runtime_error("event log '" + path_ + "' is closed");
  if (failed_) throw std::runtime_error("event log '" + path_ + "' failed on an earlier write");
}

void OutputFile::write_out() {
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      // Part of the buffer may be in the file: later records cannot follow it safely.
      failed_ = true;
      throw io_error("cannot write event log", path_, errno);
    }
    done += static_cast<std::size_t>(n);
  }
  buffer_.clear();
}

// ---------------------------------------------------------------- Input

std::unique_ptr<Input> Input::open_file(const std::string& path) {
  std::unique_ptr<Input> input(new Input());
  input->fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (input->fd_ < 0) throw io_error("cannot open event log", path, errno);
  struct stat st {};
  if (::fstat(input->fd_, &st) == 0 && S_ISDIR(st.st_mode))
    throw io_error("cannot open event log", path, EISDIR);
  input->stream_ = std::make_unique<google::protobuf::io::FileInputStream>(input->fd_);
  return input;
}

std::unique_ptr<Input> Input::from_memory(std::string bytes) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX))
    throw std::invalid_argument("an in-memory event log is limited to 2 GiB");
  std::unique_ptr<Input> input(new Input());
  input->memory_ = std::move(bytes);
  input->stream_ = std::make_unique<google::protobuf::io::ArrayInputStream>(
      input->memory_.data(), static_cast<int>(input->memory_.size()));
  return input;
}

Input::~Input() {
  stream_.reset();
  if (fd_ >= 0) ::close(fd_);
}

int Input::read_errno() const {
  if (fd_ < 0) return 0;
  return static_cast<const google::protobuf::io::FileInputStream&>(*stream_).GetErrno();
}

// ---------------------------------------------------------------- ReaderBase

ReaderBase::ReaderBase(std::unique_ptr<Input> input, std::string path, LogFormat format,
                       const LogOptions& options)
    : input_(std::move(input)), options_(options), path_(std::move(path)), format_(format) {}

std::optional<EventRecord> ReaderBase::fail(std::uint64_t byte_offset, std::uint64_t line_number,
                                            std::string what) {
  done_ = true;
  error_ = LogError{path_, byte_offset, line_number, records_, std::move(what)};
  return std::nullopt;
}

std::optional<EventRecord> ReaderBase::end(std::uint64_t byte_offset, std::uint64_t line_number) {
  if (const int err = input_->read_errno(); err != 0)
    return fail(byte_offset, line_number, std::string("read error: ") + std::strerror(err));
  done_ = true;
  return std::nullopt;
}

}  // namespace sigtrack::eventlog::detail
