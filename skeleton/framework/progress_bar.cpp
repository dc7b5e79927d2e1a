#include "progress_bar.h"

#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <cstring>

namespace caustic {

ProgressBar::ProgressBar(bool enabled, std::string label)
    : enabled_(enabled && isatty(fileno(stderr))), label_(std::move(label)), start_(std::chrono::steady_clock::now())
{
}

void ProgressBar::update(double fraction, const std::string& stage)
{
    if (!enabled_) return;
    constexpr int kWidth = 30;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const int filled = static_cast<int>(fraction * kWidth);
    std::string bar(filled, '#');
    bar.resize(kWidth, '.');
    std::string label = label_;
    if (!stage.empty()) label += " " + stage;
    // Padded to the longest line drawn so far, so a shorter line covers a longer one.
    char line[256];
    if (fraction > 0.0)
        std::snprintf(line, sizeof line, "%s [%s] %3.0f%%  %.1fs elapsed, ETA %.1fs", label.c_str(), bar.c_str(),
                      100.0 * fraction, elapsed, elapsed * (1.0 - fraction) / fraction);
    else
        std::snprintf(line, sizeof line, "%s [%s]   0%%  %.1fs elapsed", label.c_str(), bar.c_str(), elapsed);
    const int length = static_cast<int>(std::strlen(line));
    longest_ = std::max(longest_, length);
    std::fprintf(stderr, "\r%-*s", longest_, line);
    std::fflush(stderr);
}

void ProgressBar::finish()
{
    if (!enabled_) return;
    std::fprintf(stderr, "\r%*s\r", std::max(80, longest_), "");
    std::fflush(stderr);
}

}  // namespace caustic
