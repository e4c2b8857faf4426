// SIGINT (Ctrl-C) and SIGTERM as a request to stop, for the commands that run until told to
// (`galio live`, `galio stream`): the handler only counts, the command polls the count and
// ends cleanly. The previous handlers come back when the object goes.
#pragma once

#include <csignal>

namespace galio {

class StopSignal {
 public:
  StopSignal();
  ~StopSignal();
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  // Signals received since construction (a second one may mean: stop harder).
  int count() const;
  bool requested() const { return count() > 0; }

 private:
  struct sigaction old_int_, old_term_;
};

}  // namespace galio
