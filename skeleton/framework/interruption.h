// Ctrl-C (SIGINT) and SIGTERM during a render.
//
// The first signal asks the render loop to stop: the tiles being rendered are finished,
// no new one is started, and the trace program writes what was done, with each pixel's
// true number of estimates and `interrupted = 1` in the header. A second signal ends the
// program at once (by that signal, so the shell sees it), after removing the temporary file
// being written, if any: the file at the output path is then the previous one, untouched.
#pragma once

#include <atomic>
#include <filesystem>

namespace caustic {

// Installs the handlers for SIGINT and SIGTERM (the trace programs call it; tests do not).
void installInterruptHandlers();

// Set by the first signal; the render loop reads it between tiles.
const std::atomic<bool>& interruptRequested();

// The signal that asked to stop (SIGINT, SIGTERM), or 0.
int interruptSignal();

// While one of these lives, a second signal removes `path` before the program ends. One at
// a time: the trace program writes one file after the other.
class TemporaryFileGuard {
public:
    explicit TemporaryFileGuard(const std::filesystem::path& path);
    ~TemporaryFileGuard();
    TemporaryFileGuard(const TemporaryFileGuard&) = delete;
    TemporaryFileGuard& operator=(const TemporaryFileGuard&) = delete;
};

}  // namespace caustic
