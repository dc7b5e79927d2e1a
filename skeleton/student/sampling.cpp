#include "sampling.h"

namespace caustic {

Vec3 sampleCosineHemisphere(const Vec3& normal, double u1, double u2)
{
    // Malley's method: a uniform point on the unit disk, lifted onto the hemisphere.
    const double radius = std::sqrt(u1);
    const double phi = 2.0 * kPi * u2;
    const Vec3 local(radius * std::cos(phi), radius * std::sin(phi), std::sqrt(std::max(0.0, 1.0 - u1)));
    return OrthonormalBasis(normal).toWorld(local);
}

}  // namespace caustic
