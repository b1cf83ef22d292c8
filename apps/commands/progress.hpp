#pragma once
// A stage's progress on stderr: on a terminal a bar redrawn in place (done/total, rate, ETA) and
// erased when the stage ends; otherwise a plain line at each further 10 % (at most one every
// 2 s), so that CI logs stay short. Nothing when quiet. Thread-safe.

#include <fmt/printf.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

#include "headway/core/progress.hpp"

namespace headway::apps {

class ProgressBar {
 public:
  ProgressBar(std::string label, std::string unit, bool enabled)
      : label_(std::move(label)),
        unit_(std::move(unit)),
        enabled_(enabled),
        tty_(enabled && isatty(fileno(stderr)) == 1),
        start_(Clock::now()),
        last_(start_) {}
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  ~ProgressBar() { Finish(); }

  // Erases the bar from the terminal (before the command prints its summary); idempotent.
  void Finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (tty_ && drawn_) std::fprintf(stderr, "\r\033[K");
    drawn_ = false;
    done_ = static_cast<std::size_t>(-1);  // later updates are ignored
  }

  // The function to hand to the stage; valid while this bar lives.
  core::ProgressFn Callback() {
    if (!enabled_) return {};
    return [this](std::size_t done, std::size_t total) { Update(done, total); };
  }

 private:
  using Clock = std::chrono::steady_clock;

  void Update(std::size_t done, std::size_t total) {
    if (total == 0) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (done <= done_) return;
    done_ = done;
    const auto now = Clock::now();
    const double since_last = std::chrono::duration<double>(now - last_).count();
    const int decile = static_cast<int>(10 * done / total);
    if (tty_) {
      if (since_last < 0.1 && done < total) return;
    } else if (decile <= decile_ || since_last < 2.0 || done >= total) {
      return;  // the command's own summary line reports the end
    }
    last_ = now;
    decile_ = decile;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? done / elapsed : 0.0;
    const double eta = rate > 0 ? (total - done) / rate : 0.0;
    std::string line;
    if (tty_) {
      constexpr int kWidth = 24;
      const int filled = static_cast<int>(kWidth * done / total);
      std::string bar(static_cast<std::size_t>(filled), '#');
      bar.resize(kWidth, '.');
      line = fmt::sprintf("\r%s [%s] %zu/%zu %s  %.1f/s  ETA %s\033[K", label_.c_str(), bar.c_str(),
                          done, total, unit_.c_str(), rate, Duration(eta).c_str());
      drawn_ = true;
    } else {
      line = fmt::sprintf("%s: %zu/%zu %s (%d %%), %.1f/s, ETA %s\n", label_.c_str(), done, total,
                          unit_.c_str(), decile * 10, rate, Duration(eta).c_str());
    }
    std::fputs(line.c_str(), stderr);
    std::fflush(stderr);
  }

  static std::string Duration(double seconds) {
    const long s = std::max(0L, static_cast<long>(seconds + 0.5));
    std::string buf;
    if (s >= 3600) {
      buf = fmt::sprintf("%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
    } else {
      buf = fmt::sprintf("%ld:%02ld", s / 60, s % 60);
    }
    return buf;
  }

  const std::string label_, unit_;
  const bool enabled_, tty_;
  const Clock::time_point start_;
  std::mutex mutex_;
  Clock::time_point last_;
  std::size_t done_ = 0;
  int decile_ = 0;
  bool drawn_ = false;
};

// `--progress`: the bar even with -q (what `headway run` passes its stages).
inline void AddProgressFlag(CLI::App* cmd, bool* progress) {
  cmd->add_flag("--progress", *progress, "Show progress on stderr even with -q");
}

}  // namespace headway::apps
