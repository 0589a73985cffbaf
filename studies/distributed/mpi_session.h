#pragma once
// famvr's place in an MPI run (issue 9). famvr initializes MPI only when it was
// started by mpirun / srun (their environment variables are present); otherwise,
// and in a build without MPI (FAMVR_WITH_MPI=OFF), it is a single process of
// rank 0 and nothing here touches MPI.

#include <cstddef>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace famvr {

class MpiSession {
 public:
  /// Initializes MPI (thread level MULTIPLE if the library offers it, at least
  /// SERIALIZED) when launched by an MPI
  /// launcher; call once from main before anything else.
  static void Start(int* argc, char*** argv);
  /// Finalizes MPI if Start initialized it (idempotent).
  static void Stop();

  static int rank();
  static int size();
  static bool distributed() { return size() > 1; }
  static bool is_root() { return rank() == 0; }
  /// True when MPI accepts calls from several threads at once (MPI_THREAD_MULTIPLE).
  static bool thread_multiple();
  /// True when famvr was built with MPI support.
  static bool compiled_with_mpi();

  /// Collective: every rank passes its status (0 = fine); all get the largest.
  static int MaxStatus(int status);
  /// Collective: rank 0's text on every rank.
  static std::string BroadcastText(const std::string& text);
  /// Collective: rank 0's indices on every rank.
  static std::vector<size_t> BroadcastIndices(const std::vector<size_t>& indices);
  /// Collective: runs `step` on rank 0 only; if it throws, every rank throws an
  /// InputError with its message (rank 0 rethrows the original), so no rank is
  /// left waiting in a later collective call.
  static void OnRoot(const std::function<void()>& step);
  /// Collective: concatenation, in rank order, of every rank's values.
  static std::vector<double> AllGather(const std::vector<double>& local);
  /// Ends every rank of the job with `exit_code` (after a failure that the other
  /// ranks cannot learn of through a collective call).
  [[noreturn]] static void Abort(int exit_code);
};

/// std::cerr on rank 0, a stream that discards everything on the other ranks:
/// every rank of an MPI run meets the same messages, rank 0 alone prints them.
std::ostream& RootLog();

/// Finalizes MPI at scope exit (main's last line of defence, also on exceptions).
struct MpiSessionGuard {
  MpiSessionGuard(int* argc, char*** argv) { MpiSession::Start(argc, argv); }
  ~MpiSessionGuard() { MpiSession::Stop(); }
  MpiSessionGuard(const MpiSessionGuard&) = delete;
  MpiSessionGuard& operator=(const MpiSessionGuard&) = delete;
};

}  // namespace famvr
