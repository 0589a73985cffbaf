#include "studies/distributed/work_queue.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "base/input_error.h"
#include "studies/distributed/mpi_session.h"

#ifdef FAMVR_HAVE_MPI
#include <mpi.h>
#endif

namespace famvr {

namespace {

/// First failure of a chunk: item, text, kind.
struct ChunkFailure {
  bool failed = false;
  size_t item = 0;
  std::string message;
  bool input_error = false;
};

/// Evaluates items [begin, end) in this thread; values[(i - begin) * per_item ...].
ChunkFailure EvaluateRange(size_t begin, size_t end, size_t per_item,
                           const std::function<void(size_t, double*)>& evaluate, std::vector<double>& values,
                           std::vector<char>& done) {
  values.assign((end - begin) * per_item, 0.0);
  done.assign(end - begin, 0);
  for (size_t item = begin; item < end; ++item) {
    try {
      evaluate(item, values.data() + (item - begin) * per_item);
      done[item - begin] = 1;
    } catch (const std::exception& e) {
      return {true, item, e.what(), dynamic_cast<const InputError*>(&e) != nullptr};
    }
  }
  return {};
}

#ifdef FAMVR_HAVE_MPI
// Every OpenMP thread of a worker rank is a "lane" that talks to rank 0 on its
// own tags (MPI_THREAD_MULTIPLE), so no thread waits for another at a barrier.
constexpr int kTagResult = 1000;  // + lane: doubles [count, failed_item or -1, input_error, (item, values...)...]
constexpr int kTagError = 3000;   // + lane: error text of a failed item
constexpr int kTagWork = 5000;    // + lane: two unsigned long long [begin, end); begin == end: no more work
constexpr int kMaxLanes = 1000;

std::vector<double> PackResults(size_t begin, size_t per_item, const std::vector<double>& values,
                                const std::vector<char>& done, const ChunkFailure& failure) {
  std::vector<double> message{0.0, failure.failed ? static_cast<double>(failure.item) : -1.0,
                              failure.input_error ? 1.0 : 0.0};
  size_t count = 0;
  for (size_t k = 0; k < done.size(); ++k) {
    if (!done[k]) continue;
    ++count;
    message.push_back(static_cast<double>(begin + k));
    message.insert(message.end(), values.begin() + static_cast<long>(k * per_item),
                   values.begin() + static_cast<long>((k + 1) * per_item));
  }
  message[0] = static_cast<double>(count);
  return message;
}
#endif

}  // namespace

WorkQueueOutcome RunWorkQueue(const WorkQueueOptions& options,
                              const std::function<void(size_t item, double* values)>& evaluate,
                              const std::function<void(size_t item, const double* values)>& on_item) {
  const int threads = std::max(1, options.threads);
  const size_t per_item = options.values_per_item;
  const size_t chunk = options.chunk > 0 ? options.chunk : 1;
  WorkQueueOutcome outcome;

  // The queue (rank 0) and the first failure, shared by rank 0's server thread
  // and its own evaluating threads.
  std::mutex mutex;
  size_t next = 0;
  ChunkFailure first_failure;
  const auto take_chunk = [&](size_t* begin, size_t* end) {
    const std::lock_guard<std::mutex> lock(mutex);
    if (first_failure.failed || next >= options.items) return false;
    *begin = next;
    *end = std::min(options.items, next + chunk);
    next = *end;
    return true;
  };
  const auto record = [&](const ChunkFailure& failure) {
    const std::lock_guard<std::mutex> lock(mutex);
    if (failure.failed && (!first_failure.failed || failure.item < first_failure.item)) first_failure = failure;
  };
  std::mutex on_item_mutex;
  const auto deliver = [&](size_t item, const double* values) {
    const std::lock_guard<std::mutex> lock(on_item_mutex);
    on_item(item, values);
  };

#ifdef FAMVR_HAVE_MPI
  // Lanes per worker rank: its threads (one when MPI cannot take calls from several threads).
  int lanes = MpiSession::thread_multiple() ? std::min(threads, kMaxLanes) : 1;
  int total_worker_lanes = 0;
  if (MpiSession::distributed()) {
    int mine = MpiSession::is_root() ? 0 : lanes;
    MPI_Allreduce(&mine, &total_worker_lanes, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  }
#endif

  if (MpiSession::is_root()) {
#ifdef FAMVR_HAVE_MPI
    std::thread server;
    if (MpiSession::distributed()) {
      server = std::thread([&] {
        int active_lanes = total_worker_lanes;
        std::vector<double> message;
        while (active_lanes > 0) {
          int flag = 0;
          MPI_Status status;
          MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
          if (!flag || status.MPI_TAG < kTagResult || status.MPI_TAG >= kTagResult + kMaxLanes) {
            std::this_thread::sleep_for(std::chrono::microseconds(100));  // poll without burning a core
            continue;
          }
          const int lane = status.MPI_TAG - kTagResult;
          int length = 0;
          MPI_Get_count(&status, MPI_DOUBLE, &length);
          message.resize(static_cast<size_t>(length));
          MPI_Recv(message.data(), length, MPI_DOUBLE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
                   MPI_STATUS_IGNORE);
          const size_t count = static_cast<size_t>(message[0]);
          for (size_t i = 0; i < count; ++i) {
            const double* entry = message.data() + 3 + i * (1 + per_item);
            deliver(static_cast<size_t>(entry[0]), entry + 1);
          }
          if (message[1] >= 0.0) {
            MPI_Status text_status;
            MPI_Probe(status.MPI_SOURCE, kTagError + lane, MPI_COMM_WORLD, &text_status);
            int text_length = 0;
            MPI_Get_count(&text_status, MPI_CHAR, &text_length);
            std::string text(static_cast<size_t>(text_length), '\0');
            MPI_Recv(text.data(), text_length, MPI_CHAR, status.MPI_SOURCE, kTagError + lane, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE);
            record({true, static_cast<size_t>(message[1]),
                    text + " (on rank " + std::to_string(status.MPI_SOURCE) + ")", message[2] != 0.0});
          }
          unsigned long long range[2] = {0, 0};
          size_t begin = 0, end = 0;
          if (take_chunk(&begin, &end)) {
            range[0] = begin;
            range[1] = end;
          } else {
            --active_lanes;
          }
          MPI_Send(range, 2, MPI_UNSIGNED_LONG_LONG, status.MPI_SOURCE, kTagWork + lane, MPI_COMM_WORLD);
        }
      });
    }
#endif
    if (options.root_evaluates || !MpiSession::distributed()) {
      // Each thread takes items from the queue as it finishes: no barrier until the end.
#pragma omp parallel num_threads(threads)
      {
        std::vector<double> values;
        std::vector<char> done;
        size_t begin = 0, end = 0;
        while (take_chunk(&begin, &end)) {
          const ChunkFailure failure = EvaluateRange(begin, end, per_item, evaluate, values, done);
          for (size_t k = 0; k < done.size(); ++k) {
            if (done[k]) deliver(begin + k, values.data() + k * per_item);
          }
          record(failure);
        }
      }
    }
#ifdef FAMVR_HAVE_MPI
    if (server.joinable()) server.join();
#endif
    outcome.failed = first_failure.failed;
    outcome.failed_item = first_failure.item;
    outcome.message = first_failure.message;
    outcome.input_error = first_failure.input_error;
  } else {
#ifdef FAMVR_HAVE_MPI
    // Worker lanes: ask, evaluate, send the results (and a failure's text) with the next request.
#pragma omp parallel num_threads(lanes)
    {
      const int lane = omp_get_thread_num();
      std::vector<double> message{0.0, -1.0, 0.0};
      std::string error_text;
      std::vector<double> values;
      std::vector<char> done;
      for (;;) {
        MPI_Send(message.data(), static_cast<int>(message.size()), MPI_DOUBLE, 0, kTagResult + lane, MPI_COMM_WORLD);
        if (message[1] >= 0.0) {
          MPI_Send(error_text.data(), static_cast<int>(error_text.size()), MPI_CHAR, 0, kTagError + lane,
                   MPI_COMM_WORLD);
        }
        unsigned long long range[2] = {0, 0};
        MPI_Recv(range, 2, MPI_UNSIGNED_LONG_LONG, 0, kTagWork + lane, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (range[0] >= range[1]) break;  // no more work (also after a failure anywhere)
        const ChunkFailure failure = EvaluateRange(range[0], range[1], per_item, evaluate, values, done);
        message = PackResults(range[0], per_item, values, done, failure);
        error_text = failure.message;
      }
    }
#endif
  }

  // Every rank learns the outcome from rank 0.
  const int failed = MpiSession::MaxStatus(outcome.failed ? 1 : 0);
  if (MpiSession::distributed()) {
    const std::string text = MpiSession::BroadcastText(
        failed ? std::to_string(outcome.failed_item) + "\n" + (outcome.input_error ? "1" : "0") + "\n" + outcome.message
               : std::string());
    if (failed && !MpiSession::is_root()) {
      const size_t a = text.find('\n'), b = text.find('\n', a + 1);
      outcome.failed = true;
      outcome.failed_item = std::stoull(text.substr(0, a));
      outcome.input_error = text.substr(a + 1, b - a - 1) == "1";
      outcome.message = text.substr(b + 1);
    }
  }
  return outcome;
}

}  // namespace famvr
