#pragma once
// Output files that never destroy what the user pointed at.
//
// A result is written only after the computation succeeded, and how it reaches the target
// depends on what the target is:
//   - missing, or a plain regular file: written to a temporary name beside it and renamed over
//     it, so a failure leaves neither a partial file nor a temporary one;
//   - a symbolic link, a device, a FIFO or a socket (`/dev/stdout`, a pipe to another program,
//     `/dev/null`): written through, never replaced. The whole content is formatted in memory
//     first, so only an I/O error of the target itself can interrupt it, and that error
//     (`/dev/full`: no space left on device) is reported and turns into a non-zero exit;
//   - a directory, a dangling link, or a path whose folder does not exist or is not
//     writable: refused before any work (checkOutputPath).
#include <functional>
#include <ostream>
#include <string>

namespace flapbody::app {

/// Refuses an output target that cannot be written (std::invalid_argument naming `flag` and
/// `path`). Called before the computation, so a bad path costs nothing.
void checkOutputPath(const std::string& flag, const std::string& path);

/// Writes `path` through `write` by the rules above. Throws std::runtime_error naming the path
/// and the system's reason when it cannot.
void writeOutputFile(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace flapbody::app
