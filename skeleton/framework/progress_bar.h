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
    // fraction done, in [0, 1]; stage, e.g. "pass 2/8, tracing photons", follows the label.
    void update(double fraction, const std::string& stage = "");
    void finish();  // clears the line
    bool enabled() const { return enabled_; }

private:
    bool enabled_;
    std::string label_;
    std::chrono::steady_clock::time_point start_;
    int longest_ = 0;  // characters of the longest line drawn
};

}  // namespace caustic
