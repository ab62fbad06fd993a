// A fixed set of worker threads that run index ranges of one task at a time; results do
// not depend on the number of threads because each index is independent.
#ifndef SRL_HOST_THREAD_POOL_H_
#define SRL_HOST_THREAD_POOL_H_

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace srl::host {

class ThreadPool {
 public:
  // `threads` workers in total, the calling thread included (1: no extra threads).
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  // Runs fn(i) for i in [0, count), split into contiguous chunks, and waits. If any call
  // throws, rethrows the exception of the lowest chunk.
  void ParallelFor(int count, const std::function<void(int)>& fn);

 private:
  void Worker(int id);
  void RunChunk(int chunk);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(int)>* task_ = nullptr;
  int count_ = 0;
  int generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::vector<std::exception_ptr> errors_;
};

}  // namespace srl::host

#endif  // SRL_HOST_THREAD_POOL_H_
