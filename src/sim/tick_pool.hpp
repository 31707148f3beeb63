#pragma once
// The threads of one simulation's ticks (docs/benchmarks.md "Threads"): the calling thread and
// threads - 1 workers share out each parallel loop of a stage in chunks (every robot's work
// depends only on its index, so the outputs are the same for any thread count, whoever runs it).
//
// Each thread has a share of every loop: the k-th of threads() equal runs of consecutive chunks,
// claimed through a counter of its own (uncontended). Since the stages all loop over the robots,
// a thread works on about the same robots in every loop of every tick, and their state stays in
// its core's cache instead of moving between the cores at every loop. A thread whose share is
// done takes the chunks left in the others' (a preempted or slower thread holds up only the chunk
// it is running).
//
// Why not a oneTBB arena, as before: a tick has a few parallel loops of 0.05-0.5 ms with short
// serial parts in between, and oneTBB's workers go to sleep as soon as the arena runs dry. Waking
// one again costs tens of microseconds on a virtual machine, and more when the machine is busy, so
// the caller had done most of each loop before the worker arrived (on the 2-core VM the worker ran
// a few percent of the chunks). Here a worker stays awake between the loops of a run: it spins on
// the generation counter for up to kSpin_us of its own CPU time after its last job, and only then
// sleeps on it (std::atomic::wait). Nothing is allocated per loop.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace fleetform::sim {

class TickPool {
 public:
  /// How long an idle worker keeps looking for the next loop before it sleeps (its CPU time).
  static constexpr double kSpin_us = 300.0;
  /// The most threads a pool has (each thread's claims are one cache line): more are capped.
  static constexpr int kMaxThreads = 64;

  /// @pre threads >= 2 (the caller is one of them); more than kMaxThreads are capped.
  /// @throws std::invalid_argument otherwise; std::system_error when a thread cannot be started.
  explicit TickPool(int threads);
  ~TickPool();
  TickPool(const TickPool&) = delete;
  TickPool& operator=(const TickPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  /// The calling thread's slot in the pool that runs it: 1 .. threads() - 1 on a worker, 0 on any
  /// other thread (the caller of for_ranges). Stages index per-thread scratch with it.
  static int thread_slot();

  /// Runs f(begin, end) over [0, count) in chunks of `grain` (the last one shorter) on every
  /// thread of the pool, the caller included; returns when all are done. An exception of f is
  /// rethrown here (the one of the lowest chunk that threw) once every chunk has finished.
  /// Not re-entrant: f must not call for_ranges of the same pool.
  template <class F>
  void for_ranges(std::size_t count, std::size_t grain, F&& f) {
    struct Thunk {
      static void call(void* fn, std::size_t begin, std::size_t end) {
        (*static_cast<std::remove_reference_t<F>*>(fn))(begin, end);
      }
    };
    run(count, grain, &Thunk::call, static_cast<void*>(&f));
  }

 private:
  using ChunkFn = void (*)(void*, std::size_t, std::size_t);
  /// A loop: its function, range, chunk size and where each thread's share of the chunks ends.
  /// Two slots, the loop of generation g in slot g % 2, read only by threads that then claim a
  /// chunk of g (see work_on()).
  struct Job {
    std::atomic<ChunkFn> fn{nullptr};
    std::atomic<void*> data{nullptr};
    std::atomic<std::size_t> count{0}, grain{1};
    std::atomic<std::uint32_t> end[kMaxThreads] = {};
  };
  /// Thread k's share of the current loop: generation (high 32 bits) and its next chunk (low 32
  /// bits), on a cache line of its own so that claiming from one's own share is uncontended.
  struct alignas(64) Share {
    std::atomic<std::uint64_t> next{0};
  };

  void run(std::size_t count, std::size_t grain, ChunkFn fn, void* data);
  /// Runs chunks of generation `gen` while there are any, its own share first (slot `slot`),
  /// then what is left of the others'; adds the number it ran to done_.
  void work_on(std::uint32_t gen, int slot);
  /// Claims and runs chunks of share `share` of generation `gen`; the number it ran.
  std::size_t drain(std::uint32_t gen, const Job& job, int share);
  void worker_loop(int slot);
  /// Wakes every worker with a last, empty generation and joins them.
  void stop_workers();
  void record_error(std::size_t chunk);

  int threads_ = 1;
  // The generation of the current loop (high 32 bits; workers watch it).
  std::atomic<std::uint64_t> ticket_{0};
  alignas(64) std::atomic<std::size_t> done_{0};  // chunks of the current generation finished
  alignas(64) std::atomic<int> sleepers_{0};
  std::atomic<bool> stop_{false};
  Share shares_[kMaxThreads];
  Job jobs_[2];
  std::mutex error_mutex_;
  std::exception_ptr error_;
  std::size_t error_chunk_ = 0;
  std::vector<std::thread> workers_;
};

}  // namespace fleetform::sim
