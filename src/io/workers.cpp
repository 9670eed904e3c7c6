#include "io/workers.hpp"

#include <sched.h>

#include <algorithm>
#include <stdexcept>

namespace antservo::io {

namespace {
/// Spins until pred() or kSpin has passed; pred()'s last value.
template <class Pred>
bool spin_until(Pred pred) {
  const auto end = std::chrono::steady_clock::now() + Workers::kSpin;
  for (int i = 0;; ++i) {
    if (pred()) return true;
    if ((i & 63) == 63) {
      if (std::chrono::steady_clock::now() > end) return pred();
      std::this_thread::yield();  // a part waiting for the processor (more parts than processors) gets it
    }
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
}
}  // namespace

Workers::Workers(std::size_t parts) : parts_(parts) {
  if (parts == 0) throw std::invalid_argument("Workers: parts must be at least 1");
  threads_.reserve(parts - 1);
  for (std::size_t p = 1; p < parts; ++p) threads_.emplace_back([this, p] { loop(p); });
}

Workers::~Workers() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (auto& t : threads_) t.join();
}

std::size_t Workers::for_this_machine(std::size_t most) {
  // the processors this process may run on (a Slurm or taskset mask), not all of the machine's
  std::size_t n = std::thread::hardware_concurrency();
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) n = static_cast<std::size_t>(CPU_COUNT(&set));
  return std::clamp<std::size_t>(n, 1, std::max<std::size_t>(most, 1));
}

void Workers::run(const std::function<void(std::size_t)>& body) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    body_ = &body;
    error_ = nullptr;
    running_.store(parts_ - 1);
    generation_.fetch_add(1);  // under the mutex: a worker about to sleep sees it
  }
  start_.notify_all();
  std::exception_ptr mine;
  try {
    body(0);
  } catch (...) {
    mine = std::current_exception();
  }
  if (!spin_until([this] { return running_.load() == 0; })) {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return running_.load() == 0; });
  }
  std::lock_guard<std::mutex> lock(mutex_);
  body_ = nullptr;
  if (mine) std::rethrow_exception(mine);
  if (error_) std::rethrow_exception(error_);
}

void Workers::loop(std::size_t part) {
  unsigned long seen = 0;
  for (;;) {
    const auto started = [&] { return stop_.load() || generation_.load() != seen; };
    if (!spin_until(started)) {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, started);
    }
    const std::function<void(std::size_t)>* body;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stop_) return;
      seen = generation_.load();
      body = body_;
    }
    std::exception_ptr e;
    try {
      (*body)(part);
    } catch (...) {
      e = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (e && !error_) error_ = e;
    if (running_.fetch_sub(1) == 1) done_.notify_one();
  }
}

}  // namespace antservo::io
