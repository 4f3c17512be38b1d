#pragma once
// Internal: the threads that compute the synchronous routes (/v1/plan, /v1/evaluate).

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace robopack::serve {

/// A fixed pool of planning threads with a bounded number of requests waiting for one.
///
/// cpp-httplib serves each connection on a thread of its own (64 by default). Were the planner to
/// run on those, every connection thread that ever planned would keep the stack pages and the
/// malloc arena the planner touched, and the server's memory would follow the number of clients
/// it has seen. Here a connection thread only hands its request over and waits; the planner's
/// memory is that of `threads` threads however many clients connect.
class PlanPool {
 public:
  enum class Got { done, too_many_waiting, timed_out };

  PlanPool() = default;
  PlanPool(const PlanPool&) = delete;
  PlanPool& operator=(const PlanPool&) = delete;
  ~PlanPool() { stop(); }

  /// Starts `threads` threads (>= 1); beyond the idle threads, `max_waiting` requests may wait.
  void start(int threads, int max_waiting);
  /// Ends the threads once the queue is empty. Call it when no connection can submit any more.
  void stop();

  /// Runs `task` on a pool thread and waits for it to end; its exception is rethrown here.
  /// too_many_waiting: refused at once; timed_out: no thread took it within `wait_s` seconds.
  Got run(double wait_s, const std::function<void()>& task);

  int busy() const;     ///< Tasks running.
  int waiting() const;  ///< Tasks waiting for a thread.

 private:
  // One request: its caller waits on `cv` (under mutex_) until a thread has taken it, then
  // until it is done.
  struct Task {
    const std::function<void()>* fn = nullptr;
    bool taken = false, done = false;
    std::exception_ptr error;
    std::condition_variable cv;
  };
  void loop();

  mutable std::mutex mutex_;
  std::condition_variable work_cv_;
  std::deque<std::shared_ptr<Task>> queue_;
  std::vector<std::thread> threads_;
  int busy_ = 0, max_waiting_ = 0;
  bool stopping_ = false;
};

}  // namespace robopack::serve
