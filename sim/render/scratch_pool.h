#pragma once
// Scratch memory in sim/render, one idiom by scope:
// - a leaf loop's body (one tile, one row: nothing parallel inside it)
//   reuses a thread_local buffer, resized on use (TileScratch, RowBuffers);
// - buffers a whole call holds (a frame's glare, its specular radiance) come
//   from a ScratchPool: calls may run concurrently, or one inside another's
//   parallel loop by TBB's work stealing, where a thread_local would be
//   shared by both.

#include <memory>
#include <mutex>
#include <vector>

namespace ptisim::sim {

// A thread-safe free list of T, so buffers outlive the call that used them
// (allocating megabytes a frame costs more in page faults than the work).
template <typename T>
class ScratchPool {
 public:
  // A buffer held until the lease ends, then returned to the pool.
  class Lease {
   public:
    Lease(ScratchPool* pool, std::unique_ptr<T> item)
        : pool_(pool), item_(std::move(item)) {}
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    ~Lease() { pool_->Release(std::move(item_)); }
    T* operator->() const { return item_.get(); }
    T& operator*() const { return *item_; }
    T* get() const { return item_.get(); }

   private:
    ScratchPool* pool_;
    std::unique_ptr<T> item_;
  };

  Lease Acquire() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (free_.empty()) return Lease(this, std::make_unique<T>());
    std::unique_ptr<T> item = std::move(free_.back());
    free_.pop_back();
    return Lease(this, std::move(item));
  }

 private:
  void Release(std::unique_ptr<T> item) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(item));
  }

  std::mutex mutex_;
  std::vector<std::unique_ptr<T>> free_;
};

}  // namespace ptisim::sim
