// The synchronous routes' planning threads (src/serve/plan_pool.hpp): a fixed set of threads, a
// bounded wait, errors carried back to the connection that asked.
#include "../../src/serve/plan_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace {

using robopack::serve::PlanPool;

TEST(PlanPool, ManyCallersRunOnTheFixedThreadsAtMostTwoAtOnce) {
  PlanPool pool;
  pool.start(2, 100);
  std::mutex m;
  std::set<std::thread::id> ran_on;
  std::atomic<int> now{0}, most{0};
  std::vector<std::thread> callers;
  std::atomic<int> done{0};
  for (int c = 0; c < 16; ++c)
    callers.emplace_back([&] {
      for (int k = 0; k < 10; ++k) {
        const PlanPool::Got got = pool.run(30, [&] {
          const int n = ++now;
          int seen = most.load();
          while (n > seen && !most.compare_exchange_weak(seen, n)) {
          }
          {
            const std::lock_guard<std::mutex> lock(m);
            ran_on.insert(std::this_thread::get_id());
          }
          std::this_thread::sleep_for(std::chrono::microseconds(200));
          --now;
        });
        if (got == PlanPool::Got::done) ++done;
      }
    });
  for (std::thread& t : callers) t.join();
  EXPECT_EQ(done.load(), 160);
  EXPECT_LE(ran_on.size(), 2U);
  EXPECT_LE(most.load(), 2);
  for (std::thread& t : callers) EXPECT_EQ(ran_on.count(t.get_id()), 0U);
  EXPECT_EQ(pool.busy(), 0);
  EXPECT_EQ(pool.waiting(), 0);
}

TEST(PlanPool, TheTasksExceptionReachesItsCaller) {
  PlanPool pool;
  pool.start(1, 0);
  EXPECT_THROW(pool.run(1, [] { throw std::invalid_argument("bad order"); }), std::invalid_argument);
  int x = 0;
  EXPECT_EQ(pool.run(1, [&] { x = 7; }), PlanPool::Got::done);  // the thread survived it
  EXPECT_EQ(x, 7);
}

TEST(PlanPool, AFullPoolRefusesAtOnceOrAfterTheWait) {
  PlanPool pool;
  pool.start(1, 1);
  std::promise<void> release;
  std::shared_future<void> gate = release.get_future().share();
  std::promise<void> running;
  std::thread holder([&] { pool.run(30, [&] { running.set_value(); gate.wait(); }); });
  running.get_future().wait();
  EXPECT_EQ(pool.busy(), 1);
  // One may wait: it is not taken within 50 ms.
  bool ran = false;
  EXPECT_EQ(pool.run(0.05, [&] { ran = true; }), PlanPool::Got::timed_out);
  EXPECT_FALSE(ran);
  EXPECT_EQ(pool.waiting(), 0);  // the one that timed out left the queue
  // With one waiting, the next is refused at once.
  std::thread waiter([&] { EXPECT_EQ(pool.run(30, [] {}), PlanPool::Got::done); });
  while (pool.waiting() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(pool.run(30, [] {}), PlanPool::Got::too_many_waiting);
  release.set_value();
  holder.join();
  waiter.join();
  pool.stop();
}

}  // namespace
