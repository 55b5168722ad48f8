#include "floc/core/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

namespace floc {

Progress::Progress(std::string label, int64_t total)
    : label_(std::move(label)),
      total_(total),
      enabled_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() { Done(); }

void Progress::Tick(int64_t n) {
  count_ += n;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ > std::chrono::milliseconds(200)) {
    last_draw_ = now;
    Draw(false);
  }
}

void Progress::Done() {
  if (done_) return;
  done_ = true;
  if (enabled_) Draw(true);
}

void Progress::Draw(bool final_line) {
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = s > 0 ? count_ / s : 0.0;
  const double eta = rate > 0 ? (total_ - count_) / rate : 0.0;
  std::fprintf(stderr, "\r%s: %lld/%lld  %.1f/s  ETA %.0fs   %s", label_.c_str(),
               static_cast<long long>(count_), static_cast<long long>(total_), rate,
               final_line ? 0.0 : eta, final_line ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace floc
