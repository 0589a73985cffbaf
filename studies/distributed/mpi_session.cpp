#include "studies/distributed/mpi_session.h"

#include <cstdlib>
#include <exception>
#include <iostream>
#include <stdexcept>

#include "base/input_error.h"

#ifdef FAMVR_HAVE_MPI
#include <mpi.h>
#endif

namespace famvr {

namespace {
bool g_initialized = false;
int g_rank = 0;
int g_size = 1;
bool g_thread_multiple = false;

/// Launchers set these: Open MPI's mpirun, PMIx (srun --mpi=pmix), PMI-1/2 (srun, MPICH, Intel MPI).
bool LaunchedByMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}
}  // namespace

bool MpiSession::compiled_with_mpi() {
#ifdef FAMVR_HAVE_MPI
  return true;
#else
  return false;
#endif
}

void MpiSession::Start([[maybe_unused]] int* argc, [[maybe_unused]] char*** argv) {
#ifdef FAMVR_HAVE_MPI
  if (g_initialized || !LaunchedByMpi()) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_MULTIPLE, &provided);
  if (provided < MPI_THREAD_SERIALIZED) {
    MPI_Finalize();
    throw std::runtime_error("the MPI library does not support MPI_THREAD_SERIALIZED");
  }
  g_initialized = true;
  g_thread_multiple = provided >= MPI_THREAD_MULTIPLE;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
#endif
}

void MpiSession::Stop() {
#ifdef FAMVR_HAVE_MPI
  if (!g_initialized) return;
  g_initialized = false;
  MPI_Finalize();
#endif
}

int MpiSession::rank() { return g_rank; }
bool MpiSession::thread_multiple() { return g_thread_multiple; }
int MpiSession::size() { return g_size; }

int MpiSession::MaxStatus(int status) {
#ifdef FAMVR_HAVE_MPI
  if (g_initialized && g_size > 1) {
    int all = 0;
    MPI_Allreduce(&status, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return all;
  }
#endif
  return status;
}

std::string MpiSession::BroadcastText(const std::string& text) {
#ifdef FAMVR_HAVE_MPI
  if (g_initialized && g_size > 1) {
    int length = static_cast<int>(text.size());
    MPI_Bcast(&length, 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::string out = g_rank == 0 ? text : std::string(static_cast<size_t>(length), '\0');
    MPI_Bcast(out.data(), length, MPI_CHAR, 0, MPI_COMM_WORLD);
    return out;
  }
#endif
  return text;
}

std::vector<size_t> MpiSession::BroadcastIndices(const std::vector<size_t>& indices) {
#ifdef FAMVR_HAVE_MPI
  if (g_initialized && g_size > 1) {
    unsigned long long count = indices.size();
    MPI_Bcast(&count, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    std::vector<unsigned long long> data(indices.begin(), indices.end());
    data.resize(count);
    MPI_Bcast(data.data(), static_cast<int>(count), MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    return std::vector<size_t>(data.begin(), data.end());
  }
#endif
  return indices;
}

void MpiSession::OnRoot(const std::function<void()>& step) {
  if (!distributed()) {
    step();
    return;
  }
  std::exception_ptr failure;
  std::string message;
  if (is_root()) {
    try {
      step();
    } catch (const std::exception& e) {
      failure = std::current_exception();
      message = e.what();
    }
  }
  const std::string shared = BroadcastText(failure ? "1" + message : std::string("0"));
  if (shared.empty() || shared[0] == '0') return;
  if (failure) std::rethrow_exception(failure);
  throw InputError(shared.substr(1));
}

std::vector<double> MpiSession::AllGather(const std::vector<double>& local) {
#ifdef FAMVR_HAVE_MPI
  if (g_initialized && g_size > 1) {
    int count = static_cast<int>(local.size());
    std::vector<int> counts(static_cast<size_t>(g_size)), offsets(static_cast<size_t>(g_size));
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    int total = 0;
    for (int r = 0; r < g_size; ++r) {
      offsets[r] = total;
      total += counts[r];
    }
    std::vector<double> all(static_cast<size_t>(total));
    MPI_Allgatherv(local.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE,
                   MPI_COMM_WORLD);
    return all;
  }
#endif
  return local;
}

std::ostream& RootLog() {
  static std::ostream discard(nullptr);
  return MpiSession::is_root() ? std::cerr : discard;
}

void MpiSession::Abort(int exit_code) {
#ifdef FAMVR_HAVE_MPI
  if (g_initialized) MPI_Abort(MPI_COMM_WORLD, exit_code);
#endif
  std::exit(exit_code);
}

}  // namespace famvr
