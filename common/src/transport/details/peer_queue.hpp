#pragma once
// The bounded per-subscriber send queue and its policy: beyond `max_frames` or `max_bytes` the
// oldest frames are dropped (a slow subscriber loses data, the publisher never waits), and motor
// commands are latest-wins (a waiting command is replaced by a newer one). Not thread-safe: the
// session guards it with its mutex.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "sigtrack/proto/sigtrack.pb.h"

namespace sigtrack::transport::details {

class PeerQueue {
 public:
  PeerQueue(std::size_t max_frames, std::size_t max_bytes)
      : max_frames_(max_frames), max_bytes_(max_bytes) {}

  // Returns how many frames were dropped to make room.
  std::size_t push(v1::MessageType type, std::shared_ptr<const std::string> frame) {
    if (type == v1::MOTOR_COMMAND) {
      for (auto it = items_.begin(); it != items_.end();) {
        if (it->type == v1::MOTOR_COMMAND) {
          bytes_ -= it->frame->size();
          it = items_.erase(it);
          ++superseded_;
        } else {
          ++it;
        }
      }
    }
    bytes_ += frame->size();
    items_.push_back({type, std::move(frame)});
    std::size_t dropped = 0;
    // Always keep the newest frame, even if it alone is over the byte bound.
    while (items_.size() > 1 && (items_.size() > max_frames_ || bytes_ > max_bytes_)) {
      bytes_ -= items_.front().frame->size();
      items_.pop_front();
      ++dropped;
    }
    dropped_ += dropped;
    return dropped;
  }

  // Moves up to `max_frames` / about `max_bytes` from the front into `out`.
  void take(std::vector<std::shared_ptr<const std::string>>& out, std::size_t max_frames,
            std::size_t max_bytes) {
    std::size_t bytes = 0;
    while (!items_.empty() && out.size() < max_frames && bytes < max_bytes) {
      bytes += items_.front().frame->size();
      bytes_ -= items_.front().frame->size();
      out.push_back(std::move(items_.front().frame));
      items_.pop_front();
    }
  }

  void clear() {
    items_.clear();
    bytes_ = 0;
  }
  bool empty() const { return items_.empty(); }
  std::size_t frames() const { return items_.size(); }
  std::size_t bytes() const { return bytes_; }
  std::uint64_t dropped() const { return dropped_; }
  std::uint64_t superseded() const { return superseded_; }

 private:
  struct Item {
    v1::MessageType type;
    std::shared_ptr<const std::string> frame;
  };
  std::size_t max_frames_;
  std::size_t max_bytes_;
  std::deque<Item> items_;
  std::size_t bytes_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint64_t superseded_ = 0;
};

}  // namespace sigtrack::transport::details
