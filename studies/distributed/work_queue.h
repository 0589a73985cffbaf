#pragma once
// A dynamic work queue over all MPI ranks (issue 9): rank 0 hands out chunks of
// items on request, so slow items do not idle the other ranks; every rank
// (rank 0 included) evaluates chunks with its OpenMP threads, each thread asking
// for its next chunk when it is done (no barrier between chunks). Without MPI,
// or on one rank, it is a plain OpenMP loop.
//
// Determinism: an item's values depend only on the item, never on which rank
// or thread computed it, so results are identical to a one-process run.

#include <cstddef>
#include <functional>
#include <string>

namespace famvr {

struct WorkQueueOptions {
  size_t items = 0;            ///< items 0 .. items-1
  size_t values_per_item = 0;  ///< doubles each item produces
  size_t chunk = 0;            ///< items per request of one thread (0: 1)
  int threads = 1;             ///< OpenMP threads on each rank
  /// Rank 0 evaluates chunks too (between serving requests). Off: rank 0 only
  /// serves the queue (for large jobs, or to see the workers do all the work).
  bool root_evaluates = true;
};

struct WorkQueueOutcome {
  bool failed = false;
  size_t failed_item = 0;
  std::string message;  ///< the failing item's error text (also on every rank)
  bool input_error = false;
};

/// Evaluates every item. `evaluate(item, values)` fills values_per_item doubles;
/// it must be thread-safe, and may throw (InputError counts as bad input). On
/// rank 0, `on_item(item, values)` receives every item's values (from one thread
/// at a time); other ranks never call it. After a failure no new chunk is handed
/// out, the items in flight finish, and the outcome names the first failure
/// seen, identically on every rank. Collective: every rank must call it.
WorkQueueOutcome RunWorkQueue(const WorkQueueOptions& options,
                              const std::function<void(size_t item, double* values)>& evaluate,
                              const std::function<void(size_t item, const double* values)>& on_item);

}  // namespace famvr
