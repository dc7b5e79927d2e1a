// The film: per pixel, running statistics of independent radiance estimates.
//
// An "estimate" is whatever the integrator's samples are independent in: one camera
// sample for the path tracer, one whole pass (the pixel's mean over that pass) for the
// photon mapper, whose samples within a pass share a photon map. The film stores the sum,
// the sum of squares and the count of estimates; from them the grader gets the mean and
// the variance of the mean. Student code never touches the film.
#pragma once

#include "vector_math.h"

#include <cstdint>
#include <vector>

namespace caustic {

struct PixelStatistics {
    Radiance sum{0.0};
    Radiance sumOfSquares{0.0};
    std::uint32_t count = 0;

    void add(const Radiance& estimate)
    {
        sum += estimate;
        sumOfSquares += estimate * estimate;
        ++count;
    }
    Radiance mean() const { return count > 0 ? sum / double(count) : Radiance(0.0); }
    // Unbiased sample variance of the estimates divided by their count: the variance of
    // the pixel's mean. Zero with fewer than two estimates (unknown, not certain).
    Radiance varianceOfMean() const
    {
        if (count < 2) return Radiance(0.0);
        const double n = count;
        const Radiance m = sum / n;
        return glm::max(Radiance(0.0), (sumOfSquares - n * m * m) / (n - 1.0)) / n;
    }
};

class Film {
public:
    Film(int width, int height) : width_(width), height_(height), pixels_(std::size_t(width) * height) {}

    int width() const { return width_; }
    int height() const { return height_; }
    PixelStatistics& pixel(int x, int y) { return pixels_[std::size_t(y) * width_ + x]; }
    const PixelStatistics& pixel(int x, int y) const { return pixels_[std::size_t(y) * width_ + x]; }

private:
    int width_, height_;
    std::vector<PixelStatistics> pixels_;
};

}  // namespace caustic
