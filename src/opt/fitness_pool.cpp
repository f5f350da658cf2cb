#include "pgaccs/opt/fitness_pool.h"

#include <algorithm>
#include <exception>
#include <thread>

namespace pgaccs {

FitnessPool::FitnessPool(const Fitness& f, int evaluators) : f_(f), evaluators_(std::max(1, evaluators)) {}

void FitnessPool::enter() {
  const std::lock_guard<std::mutex> lock(m_);
  ++live_;
}

void FitnessPool::leave() {
  {
    const std::lock_guard<std::mutex> lock(m_);
    --live_;
  }
  cv_.notify_all();  // the runs left may now all be waiting
}

Fitness FitnessPool::caller() {
  return Fitness([this](const Point& x) { return (*this)(x); });
}

// A batch when it is full, or when no run could add to it (every run is waiting on a value).
bool FitnessPool::batch_ready() const noexcept {
  return !queue_.empty() && evaluating_ < evaluators_ &&
         (queue_.size() >= kFitnessBatch || waiting_ >= live_);
}

void FitnessPool::evaluate_some(std::unique_lock<std::mutex>& lock) {
  const std::size_t n = std::min(queue_.size(), kFitnessBatch);
  std::vector<Request*> batch(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(n));
  queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(n));
  ++evaluating_;
  lock.unlock();
  std::vector<Point> xs;
  xs.reserve(n);
  for (const Request* r : batch) xs.push_back(*r->x);
  std::vector<double> values(n);
  if (f_.many()) {
    f_.many()(xs.data(), n, values.data());
  } else {
    for (std::size_t k = 0; k < n; ++k) values[k] = f_(xs[k]);
  }
  lock.lock();
  for (std::size_t k = 0; k < n; ++k) {
    batch[k]->value = values[k];
    batch[k]->done = true;
  }
  waiting_ -= static_cast<int>(n);  // (counted here, not when each caller wakes: a woken caller is no longer waiting)
  --evaluating_;
  ++batches_;
  points_ += static_cast<long long>(n);
  cv_.notify_all();
}

double FitnessPool::operator()(const Point& x) {
  Request r{&x, 0.0, false};
  std::unique_lock<std::mutex> lock(m_);
  queue_.push_back(&r);
  ++waiting_;
  while (!r.done) {
    if (batch_ready()) {
      evaluate_some(lock);  // someone's batch (perhaps with this caller's point)
      continue;
    }
    cv_.wait(lock);
  }
  return r.value;
}

void run_pooled(FitnessPool& pool, std::size_t n, const std::function<void(std::size_t)>& body,
                const std::function<void(std::size_t done, std::size_t all)>& finished) {
  std::mutex m;
  std::exception_ptr first;
  std::size_t done = 0;
  std::vector<std::thread> threads;
  threads.reserve(n);
  for (std::size_t i = 0; i < n; ++i) pool.enter();
  for (std::size_t i = 0; i < n; ++i) {
    threads.emplace_back([&, i] {
      try {
        body(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(m);
        if (!first) first = std::current_exception();
      }
      pool.leave();
      const std::lock_guard<std::mutex> lock(m);
      ++done;
      if (finished) finished(done, n);
    });
  }
  for (std::thread& t : threads) t.join();
  if (first) std::rethrow_exception(first);
}

}  // namespace pgaccs
