// A one-line progress bar with elapsed time and ETA, drawn on stderr only when stderr is a
// terminal. Boost's progress_display (Boost.Timer) has no ETA and no rate limiting, and no
// Debian package offers a maintained C++ one, so this is the twenty lines it takes.
#pragma once

#include <chrono>
#include <string>

namespace caustic {

class ProgressBar {
public:
    // Draws nothing unless `enabled` and stderr is a terminal.
    ProgressBar(bool enabled, std::string label);
    void update(double fraction);  // fraction done, in [0, 1]
    void finish();  // clears the line

private:
    bool enabled_;
    std::string label_;
    std::chrono::steady_clock::time_point start_;
};

}  // namespace caustic
