// The tick pool (tick_pool.hpp). A loop of generation g is published by writing its job (slot
// g % 2) and every thread's share counter (generation g | first chunk of the share), then the
// generation in ticket_, which the workers watch. A chunk is claimed by a compare-exchange of a
// share counter that still carries g, so a thread that arrives late at a loop, or after it,
// claims nothing and never runs a chunk of a loop that is not the current one. All atomics are
// sequentially consistent: a slot of jobs_ is rewritten (for generation g + 2) only after every
// share counter was moved on to g + 1, which every successful claim of generation g precedes.
#include "sim/tick_pool.hpp"

#include <algorithm>
#include <ctime>
#include <stdexcept>
#include <string>
#include <utility>

namespace fleetform::sim {
namespace {

/// CPU time of the calling thread (s).
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

constexpr std::uint64_t kChunkMask = 0xffffffffULL;

/// Polls of an idle worker with a pause each before it starts to yield.
constexpr int kPausePolls = 64;

std::uint32_t generation_of(std::uint64_t ticket) {
  return static_cast<std::uint32_t>(ticket >> 32);
}

void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

/// Waits until done() is true: pause first, then give the core away (another process, or the
/// thread finishing a chunk, may need it).
template <class Done>
void spin_until(Done&& done) {
  for (int i = 0; !done(); ++i) {
    if (i < 2000) {
      cpu_relax();
    } else {
      std::this_thread::yield();
    }
  }
}

thread_local int t_slot = 0;  // set once on each worker, 0 elsewhere

}  // namespace

int TickPool::thread_slot() {
  return t_slot;
}

TickPool::TickPool(int threads) {
  if (threads < 2) {
    throw std::invalid_argument("TickPool: needs at least 2 threads, got " +
                                std::to_string(threads));
  }
  threads = std::min(threads, kMaxThreads);
  threads_ = threads;
  workers_.reserve(static_cast<std::size_t>(threads - 1));
  try {
    for (int i = 1; i < threads; ++i) {
      workers_.emplace_back([this, i] {
        t_slot = i;
        worker_loop(i);
      });
    }
  } catch (...) {
    stop_workers();  // the threads already started, before the error leaves the constructor
    throw;
  }
}

TickPool::~TickPool() {
  stop_workers();
}

void TickPool::stop_workers() {
  // A last generation without chunks wakes every worker, which then sees stop_.
  stop_.store(true);
  const std::uint32_t gen = generation_of(ticket_.load()) + 1;
  for (int k = 0; k < threads_; ++k) {
    jobs_[gen & 1].end[k].store(0);
    shares_[k].next.store(std::uint64_t{gen} << 32);
  }
  ticket_.store(std::uint64_t{gen} << 32);
  ticket_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void TickPool::run(std::size_t count, std::size_t grain, ChunkFn fn, void* data) {
  if (count == 0) return;
  grain = std::max<std::size_t>(1, grain);
  const std::size_t chunks = (count + grain - 1) / grain;
  if (chunks > kChunkMask) throw std::length_error("TickPool: too many chunks");
  const std::uint32_t gen = generation_of(ticket_.load()) + 1;
  Job& job = jobs_[gen & 1];
  job.fn.store(fn);
  job.data.store(data);
  job.count.store(count);
  job.grain.store(grain);
  // Thread k's share: chunks [k chunks / T, (k + 1) chunks / T), the same robots in every loop.
  const auto threads = static_cast<std::size_t>(threads_);
  for (std::size_t k = 0; k < threads; ++k) {
    job.end[k].store(static_cast<std::uint32_t>((k + 1) * chunks / threads));
  }
  done_.store(0);
  for (std::size_t k = 0; k < threads; ++k) {
    shares_[k].next.store((std::uint64_t{gen} << 32) | (k * chunks / threads));
  }
  ticket_.store(std::uint64_t{gen} << 32);  // publish
  if (sleepers_.load() > 0) ticket_.notify_all();
  work_on(gen, 0);
  spin_until([&] { return done_.load() >= chunks; });
  if (error_) {
    std::exception_ptr e = std::exchange(error_, nullptr);
    std::rethrow_exception(e);
  }
}

void TickPool::work_on(std::uint32_t gen, int slot) {
  const Job& job = jobs_[gen & 1];
  std::size_t ran = drain(gen, job, slot);
  for (int k = 1; k < threads_; ++k) ran += drain(gen, job, (slot + k) % threads_);
  if (ran > 0) done_.fetch_add(ran);  // once per thread and loop, after its last chunk
}

std::size_t TickPool::drain(std::uint32_t gen, const Job& job, int share) {
  std::atomic<std::uint64_t>& next = shares_[share].next;
  std::size_t ran = 0;
  while (true) {
    std::uint64_t claim = next.load();
    if (generation_of(claim) != gen) return ran;
    const std::size_t chunk = claim & kChunkMask;
    if (chunk >= job.end[share].load()) return ran;
    const ChunkFn fn = job.fn.load();
    void* data = job.data.load();
    const std::size_t count = job.count.load(), grain = job.grain.load();
    if (!next.compare_exchange_weak(claim, claim + 1)) continue;
    // Chunk `chunk` of generation `gen` is ours: the job's fields read above were its own.
    const std::size_t begin = chunk * grain;
    try {
      fn(data, begin, std::min(count, begin + grain));
    } catch (...) {
      record_error(chunk);
    }
    ++ran;
  }
}

void TickPool::record_error(std::size_t chunk) {
  std::lock_guard<std::mutex> lock(error_mutex_);
  if (!error_ || chunk < error_chunk_) {
    error_ = std::current_exception();
    error_chunk_ = chunk;
  }
}

void TickPool::worker_loop(int slot) {
  // Generation 0 is no loop: a worker that starts after the first loop was published (the
  // constructor returns before its threads run) still takes its share of that loop.
  std::uint32_t seen = 0;
  double idle_since_s = 0.0;
  int polls = 0;
  while (!stop_.load()) {
    const std::uint64_t ticket = ticket_.load();
    const std::uint32_t gen = generation_of(ticket);
    if (gen != seen) {
      seen = gen;
      work_on(gen, slot);
      polls = 0;
      continue;
    }
    // A pause-spin catches the next loop of a tick within a microsecond, without a system call
    // (on a virtual machine a call to the kernel, the CPU clock's or sched_yield's, takes
    // microseconds, and a loop published meanwhile waits for it: the serial parts between the
    // loops of a tick are a few to a few tens of microseconds). After it the worker yields between
    // polls, so that on a machine with more runnable threads than cores (its own caller among
    // them) the spinning does not take the core from the thread that has the work.
    if (++polls < kPausePolls) {
      cpu_relax();
      continue;
    }
    // The idle time is this thread's CPU time, not the wall clock's, counted from the end of the
    // pause-spin: on a busy machine a worker that was preempted for a while has not been waiting,
    // and must not go to sleep for it.
    if (polls == kPausePolls) idle_since_s = thread_cpu_s();
    std::this_thread::yield();
    if (polls % 16 != 0) continue;
    if (1e6 * (thread_cpu_s() - idle_since_s) < kSpin_us) continue;
    // Asleep until the next loop (run() notifies when it sees a sleeper; the ticket is checked
    // again after registering, so no loop is missed).
    sleepers_.fetch_add(1);
    if (ticket_.load() == ticket && !stop_.load()) ticket_.wait(ticket);
    sleepers_.fetch_sub(1);
    polls = 0;
  }
}

}  // namespace fleetform::sim
