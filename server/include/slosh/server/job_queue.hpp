#pragma once
// The bounded FIFO of job ids waiting for a worker.

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>
#include <string>

namespace slosh::server {

/// A first-in first-out queue of job ids with a capacity, shared by the request handlers (which
/// push) and the worker threads (which pop). All members are thread-safe.
class JobQueue {
 public:
  explicit JobQueue(std::size_t capacity);

  /// Appends an id; false when the queue already holds capacity ids or is closed.
  bool try_push(std::string id);

  /// Appends an id whatever the capacity (jobs recovered at start-up: nothing accepted is lost).
  void push_unbounded(std::string id);

  /// Takes the oldest id, waiting for one; nullopt once close() has been called.
  std::optional<std::string> pop();

  /// Takes an id out of the queue (a cancelled job); false when it was not there.
  bool remove(const std::string& id);

  /// Wakes every waiting pop() with nullopt; later pushes fail. Ids still queued stay queued on
  /// disk, so a restart runs them.
  void close();

  std::size_t size() const;
  std::size_t capacity() const { return capacity_; }
  bool full() const;

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::string> ids_;
  bool closed_ = false;
};

}  // namespace slosh::server
