#include "progress_bar.h"

#include <unistd.h>
#include <cstdio>

namespace caustic {

ProgressBar::ProgressBar(bool enabled, std::string label)
    : enabled_(enabled && isatty(fileno(stderr))), label_(std::move(label)), start_(std::chrono::steady_clock::now())
{
}

void ProgressBar::update(double fraction)
{
    if (!enabled_) return;
    constexpr int kWidth = 30;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const int filled = static_cast<int>(fraction * kWidth);
    std::string bar(filled, '#');
    bar.resize(kWidth, '.');
    if (fraction > 0.0)
        std::fprintf(stderr, "\r%s [%s] %3.0f%%  %.1fs elapsed, ETA %.1fs   ", label_.c_str(), bar.c_str(),
                     100.0 * fraction, elapsed, elapsed * (1.0 - fraction) / fraction);
    else
        std::fprintf(stderr, "\r%s [%s]   0%%  %.1fs elapsed   ", label_.c_str(), bar.c_str(), elapsed);
    std::fflush(stderr);
}

void ProgressBar::finish()
{
    if (!enabled_) return;
    std::fprintf(stderr, "\r%80s\r", "");
    std::fflush(stderr);
}

}  // namespace caustic
