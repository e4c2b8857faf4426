// A one-line progress bar on stderr, redrawn in place; quiet when stderr is not a terminal
// except for a line per stage, so CI logs stay short.
#pragma once

#include <chrono>
#include <string>

namespace galio {

class ProgressBar {
 public:
  // enabled = false draws nothing (a caller running several jobs shows its own progress).
  explicit ProgressBar(std::string title, bool enabled = true);
  ~ProgressBar();
  void Update(const std::string& stage, double fraction);
  void Finish();

 private:
  std::string title_;
  std::string last_stage_;
  int last_permille_ = -1;
  bool enabled_;
  bool tty_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace galio
