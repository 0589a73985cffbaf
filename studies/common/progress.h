#pragma once
// Progress of a long run on stderr: "sweep: 340/1200 (28.3 %), 512 /s, ETA 1.7 s".
// On a terminal the line is redrawn in place (at most every 0.1 s); otherwise
// (a log file, a cluster job) a full line is printed once the run has taken a
// second and then at most every `line_interval_s`. Nothing is printed for a
// short run into a file. Advance() may be called from any thread.

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <ostream>
#include <string>

namespace famvr {

class ProgressReporter {
 public:
  struct Options {
    std::string label = "progress";   ///< printed first, e.g. "sweep"
    std::string unit = "points";      ///< what is counted
    bool terminal = false;            ///< redraw one line in place (stderr is a terminal)
    bool enabled = true;              ///< false: never print
    double first_line_after_s = 1.0;  ///< not a terminal: first line after this run time
    double line_interval_s = 10.0;    ///< not a terminal: then at most this often
  };

  /// True when stderr is a terminal.
  static bool StderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

  /// `total` items to do in this run (items finished earlier, e.g. resumed, are not counted).
  ProgressReporter(size_t total, Options options, std::ostream& out)
      : total_(total), options_(std::move(options)), out_(out), start_(Clock::now()) {
    next_print_s_.store(options_.terminal ? 0.0 : options_.first_line_after_s);
  }

  /// Counts `count` more finished items and maybe prints.
  void Advance(size_t count = 1) {
    const size_t done = done_.fetch_add(count, std::memory_order_relaxed) + count;
    if (!options_.enabled) return;
    const double elapsed = Seconds(Clock::now() - start_);
    const double next = next_print_s_.load(std::memory_order_relaxed);
    if (elapsed < next) return;
    std::unique_lock lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return;  // another thread is printing
    if (elapsed < next_print_s_.load(std::memory_order_relaxed)) return;
    Print(done, elapsed, false);
    next_print_s_.store(elapsed + (options_.terminal ? 0.1 : options_.line_interval_s), std::memory_order_relaxed);
  }

  /// Ends the progress display: a final line if anything was printed.
  void Finish() {
    std::lock_guard lock(mutex_);
    if (printed_) Print(done_.load(), Seconds(Clock::now() - start_), true);
  }

  size_t done() const { return done_.load(); }
  double elapsed_s() const { return Seconds(Clock::now() - start_); }

  /// "12.3 s", "4 min 05 s", "2 h 07 min" for ETAs and wall times.
  static std::string DurationText(double seconds) {
    char buffer[48];
    if (!(seconds >= 0.0) || seconds > 1e9) return "?";
    if (seconds < 60) {
      std::snprintf(buffer, sizeof buffer, "%.1f s", seconds);
    } else if (seconds < 3600) {
      const long s = static_cast<long>(seconds);
      std::snprintf(buffer, sizeof buffer, "%ld min %02ld s", s / 60, s % 60);
    } else {
      const long m = static_cast<long>(seconds / 60);
      std::snprintf(buffer, sizeof buffer, "%ld h %02ld min", m / 60, m % 60);
    }
    return buffer;
  }

 private:
  using Clock = std::chrono::steady_clock;
  static double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

  void Print(size_t done, double elapsed, bool final) {
    const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
    const double fraction = total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
    char line[256];
    if (final) {
      std::snprintf(line, sizeof line, "%s: %zu/%zu %s (%.1f %%), %.4g /s, done in %s", options_.label.c_str(), done,
                    total_, options_.unit.c_str(), 100.0 * fraction, rate, DurationText(elapsed).c_str());
    } else {
      const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : -1.0;
      std::snprintf(line, sizeof line, "%s: %zu/%zu %s (%.1f %%), %.4g /s, ETA %s", options_.label.c_str(), done,
                    total_, options_.unit.c_str(), 100.0 * fraction, rate, DurationText(eta).c_str());
    }
    const std::string text(line);
    if (options_.terminal) {
      std::string padded = text;
      if (padded.size() < last_width_) padded.append(last_width_ - padded.size(), ' ');
      last_width_ = text.size();
      out_ << '\r' << padded << (final ? "\n" : "") << std::flush;
    } else {
      out_ << text << '\n' << std::flush;
    }
    printed_ = true;
  }

  const size_t total_;
  const Options options_;
  std::ostream& out_;
  const Clock::time_point start_;
  std::atomic<size_t> done_{0};
  std::atomic<double> next_print_s_{0.0};
  std::mutex mutex_;
  bool printed_ = false;
  size_t last_width_ = 0;
};

}  // namespace famvr
