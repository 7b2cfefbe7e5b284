#include <volchange/common/progress.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <unistd.h>

namespace volchange {

void reportProgress(const ProgressCallback& callback, const std::string& stage, double fraction) {
  if (callback && !callback(stage, fraction)) throw Cancelled();
}

ProgressCallback terminalProgress(bool enabled) {
  if (!enabled || !isatty(STDERR_FILENO)) return [](const std::string&, double) { return true; };
  struct State {
    std::mutex mutex;
    std::string stage;
    std::chrono::steady_clock::time_point last{};
  };
  auto state = std::make_shared<State>();
  return [state](const std::string& stage, double fraction) {
    std::lock_guard<std::mutex> lock(state->mutex);
    const auto now = std::chrono::steady_clock::now();
    const bool done = fraction >= 1.0;
    if (stage == state->stage && !done && now - state->last < std::chrono::milliseconds(200)) return true;
    state->stage = stage;
    state->last = now;
    std::fprintf(stderr, "\r\033[K%s: %3d%%%s", stage.c_str(), static_cast<int>(fraction * 100.0 + 0.5),
                 done ? "\n" : "");
    std::fflush(stderr);
    return true;
  };
}

}  // namespace volchange
