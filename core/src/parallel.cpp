#include "marssim/core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace marssim::core {
namespace {

thread_local bool t_inside_body = false;  // this thread runs a ParallelFor body

/// Worker threads that wait between calls: a closed-loop run hands out a few
/// scans every physics step, and starting threads each time cost more than the
/// scans (clone and a fresh stack: about 1 ms a call on a virtual machine).
class WorkerPool {
 public:
  explicit WorkerPool(int workers) {
    for (int w = 1; w < workers; ++w) threads_.emplace_back([this] { Serve(); });
  }
  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
  }
  int size() const { return static_cast<int>(threads_.size()) + 1; }
  /// Runs `work` on every pool thread and on the caller; returns when all are done.
  void Run(const std::function<void()>& work) {
    {
      std::lock_guard<std::mutex> lock(m_);
      job_ = &work;
      ++generation_;
      busy_ = threads_.size();
    }
    wake_.notify_all();
    work();
    std::unique_lock<std::mutex> lock(m_);
    done_.wait(lock, [&] { return busy_ == 0; });
    job_ = nullptr;
  }

 private:
  void Serve() {
    std::uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(m_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      const std::function<void()>* job = job_;
      lock.unlock();
      (*job)();
      lock.lock();
      if (--busy_ == 0) done_.notify_one();
    }
  }

  std::mutex m_;
  std::condition_variable wake_, done_;
  const std::function<void()>* job_ = nullptr;
  std::uint64_t generation_ = 0;
  std::size_t busy_ = 0;
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

std::mutex g_pool_mutex;  // held by the one outermost ParallelFor that uses the pool
std::unique_ptr<WorkerPool> g_pool;

}  // namespace

int WorkerCount() {
  if (const char* env = std::getenv("MARSSIM_THREADS")) {
    const int n = std::atoi(env);
    if (n > 0) return n;
  }
  return std::max(1u, std::thread::hardware_concurrency());
}

void ParallelFor(std::size_t n, const std::function<void(std::size_t)>& body) {
  const int count = WorkerCount();
  const std::size_t workers = std::min<std::size_t>(count, n);
  if (workers <= 1) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  const std::function<void()> work = [&] {
    const bool outer = t_inside_body;
    t_inside_body = true;
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = n;
      }
    }
    t_inside_body = outer;
  };
  // The outermost call uses the pool; a call from inside a body (or from a
  // second thread while the pool works) starts its own threads, as all did before.
  std::unique_lock<std::mutex> pool(g_pool_mutex, std::defer_lock);
  if (!t_inside_body && pool.try_lock()) {
    if (!g_pool || g_pool->size() != count) g_pool = std::make_unique<WorkerPool>(count);
    g_pool->Run(work);
  } else {
    std::vector<std::thread> threads;
    for (std::size_t w = 1; w < workers; ++w) threads.emplace_back(work);
    work();
    for (auto& t : threads) t.join();
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace marssim::core
