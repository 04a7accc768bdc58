#include "slosh/server/job_queue.hpp"

#include <algorithm>

namespace slosh::server {

JobQueue::JobQueue(std::size_t capacity) : capacity_(capacity) {}

bool JobQueue::try_push(std::string id) {
  {
    std::lock_guard lock(mutex_);
    if (closed_ || ids_.size() >= capacity_) return false;
    ids_.push_back(std::move(id));
  }
  ready_.notify_one();
  return true;
}

void JobQueue::push_unbounded(std::string id) {
  {
    std::lock_guard lock(mutex_);
    ids_.push_back(std::move(id));
  }
  ready_.notify_one();
}

std::optional<std::string> JobQueue::pop() {
  std::unique_lock lock(mutex_);
  ready_.wait(lock, [this] { return closed_ || !ids_.empty(); });
  if (closed_) return std::nullopt;
  std::string id = std::move(ids_.front());
  ids_.pop_front();
  return id;
}

bool JobQueue::remove(const std::string& id) {
  std::lock_guard lock(mutex_);
  const auto it = std::find(ids_.begin(), ids_.end(), id);
  if (it == ids_.end()) return false;
  ids_.erase(it);
  return true;
}

void JobQueue::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  ready_.notify_all();
}

std::size_t JobQueue::size() const {
  std::lock_guard lock(mutex_);
  return ids_.size();
}

bool JobQueue::full() const {
  std::lock_guard lock(mutex_);
  return ids_.size() >= capacity_;
}

}  // namespace slosh::server
