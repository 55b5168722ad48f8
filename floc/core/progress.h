#pragma once
// Progress for long loops: rate and ETA on stderr, redrawn in place on a terminal and silent
// otherwise (logs stay clean in CI and under nohup).
#include <chrono>
#include <cstdint>
#include <string>

namespace floc {

class Progress {
 public:
  Progress(std::string label, int64_t total);
  ~Progress();
  void Tick(int64_t n = 1);
  void Done();

 private:
  void Draw(bool final_line);
  std::string label_;
  int64_t total_;
  int64_t count_ = 0;
  bool enabled_;
  bool done_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace floc
