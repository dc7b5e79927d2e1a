#include "optics.h"

namespace caustic {

double schlickReflectance(double cosLessDense, double index)
{
    const double r0 = (index - 1.0) / (index + 1.0);
    const double f0 = r0 * r0;
    const double m = 1.0 - std::clamp(cosLessDense, 0.0, 1.0);
    const double m2 = m * m;
    return f0 + (1.0 - f0) * m2 * m2 * m;
}

std::optional<Vec3> refractDirection(const Vec3& incident, const Vec3& facingNormal, double etaRatio)
{
    const double cosIncident = -glm::dot(incident, facingNormal);
    const double sin2Transmitted = etaRatio * etaRatio * std::max(0.0, 1.0 - cosIncident * cosIncident);
    if (sin2Transmitted >= 1.0) return std::nullopt;  // total internal reflection
    const double cosTransmitted = std::sqrt(1.0 - sin2Transmitted);
    return glm::normalize(etaRatio * incident + (etaRatio * cosIncident - cosTransmitted) * facingNormal);
}

}  // namespace caustic
