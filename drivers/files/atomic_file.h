// A file that appears whole or not at all: the content is written to a temporary file beside
// the target, flushed to disk, and renamed over the target only then, so a crash, a full disk
// or an exception in the middle leaves the previous file (or none), never half of a new one.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace galio {

// Calls write(stream) on a temporary file beside `path` and moves it to `path` when the stream
// is still good. Throws std::runtime_error naming `path` on any failure (the temporary file is
// removed); an exception from `write` propagates after the same clean-up.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace galio
