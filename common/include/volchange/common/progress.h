#pragma once
/// \file
/// Progress and cancellation for long computations.
///
/// Components take a ProgressCallback in their Options (as Ceres takes IterationCallbacks): called with
/// a stage name and the fraction done in [0, 1]; returning false asks the computation to stop, which it
/// does by throwing volchange::Cancelled at the next check. The CLI passes terminalProgress(); plugins
/// pass their host's callback.

#include <volchange/common/error.h>

#include <functional>
#include <string>

namespace volchange {

using ProgressCallback = std::function<bool(const std::string& stage, double fraction)>;

/// Thrown when a ProgressCallback returned false.
class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

/// Calls \p callback if set and throws Cancelled when it returns false.
void reportProgress(const ProgressCallback& callback, const std::string& stage, double fraction);

/// A callback drawing "stage: 42%" on stderr, at most a few times a second, only when stderr is a
/// terminal and \p enabled; otherwise a callback that does nothing (and never cancels).
ProgressCallback terminalProgress(bool enabled = true);

}  // namespace volchange
