// Closed forms the statistical tests compare against.
#pragma once

#include <cmath>

namespace caustic::testing {

// Irradiance at the origin (normal +y) from a Lambertian emitter of radiance 1 covering
// [0, a] x [0, b] in the plane y = h, corner on the axis: pi times the form factor of a
// differential area to a parallel rectangle.
inline double cornerIrradiance(double a, double b, double h)
{
    const double x = a / h, y = b / h;
    const double sx = std::sqrt(1 + x * x), sy = std::sqrt(1 + y * y);
    return 0.5 * (x / sx * std::atan(y / sx) + y / sy * std::atan(x / sy));
}

// ... and from [x0, x1] x [z0, z1] (relative to the point), by inclusion-exclusion.
inline double rectangleIrradiance(double x0, double x1, double z0, double z1, double h)
{
    auto signedCorner = [&](double x, double z) {
        return (x < 0 ? -1.0 : 1.0) * (z < 0 ? -1.0 : 1.0) * cornerIrradiance(std::abs(x), std::abs(z), h);
    };
    return signedCorner(x1, z1) - signedCorner(x0, z1) - signedCorner(x1, z0) + signedCorner(x0, z0);
}

// Irradiance at horizontal distance rho below a point light of intensity I at height h.
inline double pointLightIrradiance(double intensity, double h, double rho)
{
    const double d2 = h * h + rho * rho;
    return intensity * (h / std::sqrt(d2)) / d2;
}

}  // namespace caustic::testing
