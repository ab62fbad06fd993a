#include "thread_pool.h"

#include "fatal_signal.h"

namespace srl::host {

ThreadPool::ThreadPool(int threads) : errors_(threads > 0 ? threads : 1) {
  for (int id = 1; id < threads; ++id) workers_.emplace_back([this, id] { Worker(id); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::RunChunk(int chunk) {
  const int chunks = static_cast<int>(errors_.size());
  const int begin = count_ * chunk / chunks, end = count_ * (chunk + 1) / chunks;
  try {
    for (int i = begin; i < end; ++i) (*task_)(i);
  } catch (...) {
    errors_[chunk] = std::current_exception();
  }
}

void ThreadPool::Worker(int id) {
  PrepareThreadForFatalSignals();  // a stack overflow in a plugin on this thread is reported too
  int seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    RunChunk(id);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--pending_ == 0) done_.notify_one();
    }
  }
}

void ThreadPool::ParallelFor(int count, const std::function<void(int)>& fn) {
  for (auto& e : errors_) e = nullptr;
  task_ = &fn;
  count_ = count;
  if (!workers_.empty()) {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  start_.notify_all();
  RunChunk(0);
  if (!workers_.empty()) {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return pending_ == 0; });
  }
  for (auto& e : errors_) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace srl::host
