#include "images/solver_log.h"

#include <glog/logging.h>

#include <mutex>

namespace volchange::registration {

namespace {
thread_local SolverLogCapture* current_capture = nullptr;
}  // namespace

// One sink for the process, installed once: glog calls it on the thread that logged, so the thread's
// current capture is the one the message belongs to. Messages of threads without a capture are dropped.
class SolverLogSink : public google::LogSink {
 public:
  void send(google::LogSeverity, const char*, const char* base_filename, int line, const google::LogMessageTime&,
            const char* message, size_t message_len) override {
    if (current_capture)
      current_capture->messages_.push_back(std::string(base_filename) + ":" + std::to_string(line) + "] " +
                                           std::string(message, message_len));
  }
};

SolverLogCapture::SolverLogCapture() : outer_(current_capture) {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!google::IsGoogleLoggingInitialized()) {
      google::InitGoogleLogging("volchange");
      for (google::LogSeverity s : {google::GLOG_INFO, google::GLOG_WARNING, google::GLOG_ERROR, google::GLOG_FATAL})
        google::SetLogDestination(s, "");
      FLAGS_logtostderr = false;
      FLAGS_alsologtostderr = false;
      google::SetStderrLogging(google::GLOG_FATAL);
    }
    static SolverLogSink sink;
    google::AddLogSink(&sink);
  });
  current_capture = this;
}

SolverLogCapture::~SolverLogCapture() { current_capture = outer_; }

}  // namespace volchange::registration
