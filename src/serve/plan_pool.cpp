#include "plan_pool.hpp"

#include <algorithm>
#include <chrono>

namespace robopack::serve {

void PlanPool::start(int threads, int max_waiting) {
  const std::lock_guard<std::mutex> lock(mutex_);
  max_waiting_ = std::max(0, max_waiting);
  stopping_ = false;
  for (int k = 0; k < std::max(1, threads); ++k) threads_.emplace_back([this] { loop(); });
}

void PlanPool::stop() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  work_cv_.notify_all();
  for (std::thread& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

PlanPool::Got PlanPool::run(double wait_s, const std::function<void()>& task) {
  auto t = std::make_shared<Task>();
  t->fn = &task;
  std::unique_lock<std::mutex> lock(mutex_);
  const int idle = static_cast<int>(threads_.size()) - busy_;
  if (static_cast<int>(queue_.size()) >= std::max(0, idle) + max_waiting_) return Got::too_many_waiting;
  queue_.push_back(t);
  work_cv_.notify_one();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  if (!t->cv.wait_until(lock, deadline, [&] { return t->taken; })) {
    queue_.erase(std::find(queue_.begin(), queue_.end(), t));  // not taken: still queued
    return Got::timed_out;
  }
  // Taken: the planner's budgets count work, so it ends; wait for it however long it takes.
  t->cv.wait(lock, [&] { return t->done; });
  if (t->error) std::rethrow_exception(t->error);
  return Got::done;
}

void PlanPool::loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    work_cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping, nothing left
    std::shared_ptr<Task> t = queue_.front();
    queue_.pop_front();
    ++busy_;
    t->taken = true;
    t->cv.notify_one();  // its connection stops counting the wait
    lock.unlock();
    try {
      (*t->fn)();
    } catch (...) {
      t->error = std::current_exception();
    }
    lock.lock();
    --busy_;
    t->done = true;
    t->cv.notify_one();
  }
}

int PlanPool::busy() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return busy_;
}

int PlanPool::waiting() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(queue_.size());
}

}  // namespace robopack::serve
