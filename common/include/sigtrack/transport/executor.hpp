#pragma once
// Owns the io_context and the threads that run it (rclcpp's executor idea): algorithms never
// start threads of their own; publishers and subscribers run their I/O here.

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <chrono>
#include <optional>
#include <thread>
#include <vector>

namespace sigtrack::transport {

class Executor {
 public:
  explicit Executor(int threads = 1);
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  boost::asio::io_context& context() { return io_; }
  void start();  // runs the threads; idempotent
  // Lets pending work finish for up to `drain_timeout`, then stops the loop; joins the threads.
  void stop(std::chrono::milliseconds drain_timeout = std::chrono::milliseconds(300));

 private:
  boost::asio::io_context io_;
  std::optional<boost::asio::executor_work_guard<boost::asio::io_context::executor_type>> work_;
  std::vector<std::thread> threads_;
  int thread_count_;
};

}  // namespace sigtrack::transport
