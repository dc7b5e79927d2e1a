// lights_abi_probe: prints how a lights.h lays out the lights, one fact a line, so that the
// grader can tell whether objects compiled against that header and objects compiled against
// the reference's lights.h may be linked into one program (tests/grader/submission_build.py).
//
// The grader compiles the reference's files once, against the reference's lights.h; it never
// compiles them against a submission's header, which could then read them (an .incbin of
// __BASE_FILE__). So a program that pairs a submission's files with the reference's can only
// be linked, and linking is right only where both sides agree on what they share: the
// offsets of the members the framework and photon emission read, the vtable slots of the
// functions direct lighting calls, and the layout of LightInformation where the one-call
// interface is declared. That is what this prints; the grader compares it with the same
// program compiled against the reference's header (and the skeleton's).
//
// Compiled against a submission's lights.h it runs in the sandbox, and what it prints is
// untrusted: a lie can only make the grader pair objects that do not fit, which costs the
// submission its own points, or grade a task with all the submission's own files.
#include "lights.h"

#include <cstddef>
#include <cstdio>
#include <cstring>
#include <type_traits>

// A header with the two-call interface only declares no LightInformation; qualified lookup
// finds this one then (a namespace's own declaration wins over a using-directive's).
namespace caustic_probe_fallback {
struct LightInformation {};
}  // namespace caustic_probe_fallback
namespace caustic {
using namespace caustic_probe_fallback;
}  // namespace caustic

namespace {

using caustic::AreaLight;
using caustic::Light;
using caustic::PointLight;

// The Itanium C++ ABI (g++ and clang on Linux) stores a pointer to a virtual member
// function as 1 + the function's byte offset in the vtable.
template <class MemberFunction>
long vtableSlot(MemberFunction function)
{
    struct Representation {
        std::ptrdiff_t pointer, adjustment;
    } raw{};
    static_assert(sizeof(MemberFunction) == sizeof(Representation), "not the Itanium C++ ABI");
    std::memcpy(&raw, &function, sizeof raw);
    if ((raw.pointer & 1) == 0) return -1;  // not virtual
    return static_cast<long>((raw.pointer - 1) / static_cast<std::ptrdiff_t>(sizeof(void*)));
}

// Information is a parameter so that the branch a header does not need is never compiled.
template <class L, class Information>
void printOneCall()
{
    if constexpr (std::is_same_v<Information, caustic_probe_fallback::LightInformation>) {
        std::printf("LightInformation absent\n");
    } else {
        std::printf("size LightInformation %zu\n", sizeof(Information));
        std::printf("offset LightInformation.direction %zu\n", offsetof(Information, direction));
        std::printf("offset LightInformation.distance %zu\n", offsetof(Information, distance));
        std::printf("offset LightInformation.attenuation %zu\n", offsetof(Information, attenuation));
    }
    if constexpr (requires { &L::getAllLightInformation; }) {
        constexpr bool declared =
            std::is_same_v<decltype(&L::getAllLightInformation), Information (L::*)(const caustic::Vec3&) const>;
        if constexpr (declared) {
            std::printf("slot getAllLightInformation %ld\n", vtableSlot(&L::getAllLightInformation));
        } else {
            std::printf("slot getAllLightInformation another-signature\n");
        }
    } else {
        std::printf("slot getAllLightInformation absent\n");
    }
}

}  // namespace

// Members of classes with virtual functions are not "standard layout"; g++ computes their
// offsets all the same, which is all this needs.
#pragma GCC diagnostic ignored "-Winvalid-offsetof"

int main()
{
    std::printf("size Light %zu\n", sizeof(Light));
    std::printf("size PointLight %zu\n", sizeof(PointLight));
    std::printf("size AreaLight %zu\n", sizeof(AreaLight));
    std::printf("offset PointLight.position %zu\n", offsetof(PointLight, position));
    std::printf("offset PointLight.intensity %zu\n", offsetof(PointLight, intensity));
    std::printf("offset PointLight.constantAttenuation %zu\n", offsetof(PointLight, constantAttenuation));
    std::printf("offset PointLight.linearAttenuation %zu\n", offsetof(PointLight, linearAttenuation));
    std::printf("offset PointLight.quadraticAttenuation %zu\n", offsetof(PointLight, quadraticAttenuation));
    std::printf("offset AreaLight.square %zu\n", offsetof(AreaLight, square));
    std::printf("offset AreaLight.emittedRadiance %zu\n", offsetof(AreaLight, emittedRadiance));
    std::printf("slot getDirection %ld\n", vtableSlot(&Light::getDirection));
    std::printf("slot getAttenuation %ld\n", vtableSlot(&Light::getAttenuation));
    printOneCall<Light, caustic::LightInformation>();
    return 0;
}
