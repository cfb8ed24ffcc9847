#include "sigtrack/transport/executor.hpp"

namespace sigtrack::transport {

Executor::Executor(int threads) : io_(threads), thread_count_(threads < 1 ? 1 : threads) {}

Executor::~Executor() { stop(); }

void Executor::start() {
  if (!threads_.empty()) return;
  work_.emplace(boost::asio::make_work_guard(io_));
  for (int i = 0; i < thread_count_; ++i) threads_.emplace_back([this] { io_.run(); });
}

void Executor::stop() {
  work_.reset();
  io_.stop();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
  io_.restart();
}

}  // namespace sigtrack::transport
