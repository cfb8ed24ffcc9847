#include "sigtrack/transport/executor.hpp"

#include <condition_variable>
#include <mutex>

namespace sigtrack::transport {

Executor::Executor(int threads) : io_(threads), thread_count_(threads < 1 ? 1 : threads) {}

Executor::~Executor() { stop(); }

void Executor::start() {
  if (!threads_.empty()) return;
  work_.emplace(boost::asio::make_work_guard(io_));
  for (int i = 0; i < thread_count_; ++i) threads_.emplace_back([this] { io_.run(); });
}

void Executor::stop(std::chrono::milliseconds drain_timeout) {
  if (threads_.empty()) return;
  // Let closes and cancellations already posted run to completion; whatever still has work
  // after the timeout is cut off.
  work_.reset();
  std::mutex mu;
  std::condition_variable cv;
  bool joined = false;
  std::thread watchdog([&] {
    std::unique_lock lock(mu);
    if (!cv.wait_for(lock, drain_timeout, [&] { return joined; })) io_.stop();
  });
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  {
    std::lock_guard lock(mu);
    joined = true;
  }
  cv.notify_all();
  watchdog.join();
  threads_.clear();
  io_.restart();
}

}  // namespace sigtrack::transport
