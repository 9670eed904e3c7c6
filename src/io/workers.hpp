#pragma once
// A fixed set of threads that run one function per part, again and again, for loops
// that alternate parallel and serial stages many times (freqresp's CSV). Creating a
// thread per stage costs about 0.7 ms on this virtual machine (stack mapping and TLB
// shootdowns); a waiting thread here spins for up to kSpin before it sleeps, so a
// stage that follows within that time starts in well under a microsecond.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace antservo::io {

class Workers {
 public:
  /// `parts` >= 1: part 0 runs on the calling thread, parts 1.. on their own threads.
  explicit Workers(std::size_t parts);
  ~Workers();
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;

  std::size_t parts() const { return parts_; }
  /// Runs body(p) for every p < parts() and returns when all have returned. The
  /// first exception a part throws is rethrown here (after every part has finished).
  /// Not reentrant: one run at a time, from one thread.
  void run(const std::function<void(std::size_t)>& body);

  /// The parts for this process: the processors its affinity mask allows (all of the
  /// machine's unless Slurm or taskset narrowed it), from 1 to `most`.
  static std::size_t for_this_machine(std::size_t most = 8);

  /// How long a waiting thread spins before it sleeps on a condition variable.
  static constexpr std::chrono::microseconds kSpin{200};

 private:
  void loop(std::size_t part);

  std::size_t parts_;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(std::size_t)>* body_ = nullptr;
  std::atomic<unsigned long> generation_{0};
  std::atomic<std::size_t> running_{0};
  std::atomic<bool> stop_{false};
  std::exception_ptr error_;  // guarded by mutex_
};

}  // namespace antservo::io
