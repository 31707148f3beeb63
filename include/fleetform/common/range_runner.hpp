#pragma once
// A loop over [0, count) cut into chunks that someone else may share out over threads (the
// simulation's own, src/sim/tick_pool.hpp): what a component that has parallel work but no
// threads of its own (formation::ContactMonitor, formation::NeighborGrid) is given. The caller
// decides the chunking, so results that are combined chunk by chunk in chunk order do not depend
// on how many threads ran the chunks. Nothing is allocated per loop (the body is passed as a
// pointer and a trampoline).
#include <cstddef>
#include <type_traits>

namespace fleetform {

class RangeRunner {
 public:
  using ChunkFn = void (*)(void* data, std::size_t begin, std::size_t end);
  virtual ~RangeRunner() = default;

  /// Runs fn(data, begin, end) over [0, count) in chunks of at most `grain` indices (every index
  /// exactly once, chunks in any order and on any thread) and returns when all are done. An
  /// exception of fn is rethrown here.
  virtual void run(std::size_t count, std::size_t grain, ChunkFn fn, void* data) const = 0;

  /// run() with any callable f(begin, end).
  template <class F>
  void for_ranges(std::size_t count, std::size_t grain, F&& f) const {
    struct Thunk {
      static void call(void* fn, std::size_t begin, std::size_t end) {
        (*static_cast<std::remove_reference_t<F>*>(fn))(begin, end);
      }
    };
    run(count, grain, &Thunk::call, const_cast<void*>(static_cast<const void*>(&f)));
  }
};

/// for_ranges over `runner`, or at once on this thread when it is null.
template <class F>
void for_ranges(const RangeRunner* runner, std::size_t count, std::size_t grain, F&& f) {
  if (runner == nullptr) {
    if (count > 0) f(std::size_t{0}, count);
    return;
  }
  runner->for_ranges(count, grain, f);
}

}  // namespace fleetform
