#pragma once
// Ceres logs through glog, which writes to stderr when nobody initialised it (a hundred "Linear solver
// failure ... CHOLMOD warning: Matrix not positive definite" lines on a weak block). A SolverLogCapture
// keeps what Ceres logs on its thread while it lives, for the adjustment's summary: the library says what
// happened in its reports, never on stderr behind the user's back.

#include <string>
#include <vector>

namespace volchange::registration {

class SolverLogCapture {
 public:
  /// Starts capturing this thread's glog messages. The first capture of the process initialises glog when
  /// the host has not (no log files, nothing to stderr below FATAL); a host that initialised glog keeps its
  /// own settings, and the messages reach the capture as well.
  SolverLogCapture();
  ~SolverLogCapture();
  SolverLogCapture(const SolverLogCapture&) = delete;
  SolverLogCapture& operator=(const SolverLogCapture&) = delete;

  /// Messages in order, each "file:line] text".
  const std::vector<std::string>& messages() const { return messages_; }

 private:
  friend class SolverLogSink;
  std::vector<std::string> messages_;
  SolverLogCapture* outer_;  ///< a capture this one is nested in, restored at destruction
};

}  // namespace volchange::registration
