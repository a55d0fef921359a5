#include "glint/reference/state.h"

#include <cmath>
#include <string>

namespace glint {
namespace {

std::string describe(double v) {
    std::string s = std::to_string(v);
    return std::isfinite(v) ? s : (std::isnan(v) ? "NaN" : (v > 0 ? "inf" : "-inf"));
}

}  // namespace

Exponent::Exponent(double value) : value_(value) {
    // NaN fails both comparisons, so it is rejected too.
    if (!(value >= 0.0 && value <= 128.0))
        throw RangeError("expected an exponent in [0, 128], got " + describe(value));
}

SpotCutoff::SpotCutoff(double degrees) : degrees_(degrees) {
    if (!((degrees >= 0.0 && degrees <= 90.0) || degrees == 180.0))
        throw RangeError("expected a spot cutoff in [0, 90] or exactly 180, got " + describe(degrees));
}

Attenuation::Attenuation(double constant, double linear, double quadratic)
    : k_{constant, linear, quadratic} {
    for (double k : k_)
        if (!(k >= 0.0 && std::isfinite(k)))
            throw RangeError("expected finite attenuation coefficients >= 0, got " + describe(k));
}

Light Light::defaults(int index) {
    Light light;
    if (index == 0) {
        light.diffuse = Color(1.0);
        light.specular = Color(1.0);
    }
    return light;
}

Material applyColorMaterial(const Material& m, const ColorMaterial& cm, Face face,
                            const Color& currentColor) {
    if (!cm.enabled) return m;
    if (cm.face != Face::frontAndBack && cm.face != face) return m;
    Material out = m;
    switch (cm.mode) {
        case ColorMaterialMode::emission: out.emission = currentColor; break;
        case ColorMaterialMode::ambient: out.ambient = currentColor; break;
        case ColorMaterialMode::diffuse: out.diffuse = currentColor; break;
        case ColorMaterialMode::specular: out.specular = currentColor; break;
        case ColorMaterialMode::ambientAndDiffuse:
            out.ambient = currentColor;
            out.diffuse = currentColor;
            break;
    }
    return out;
}

const char* toString(ColorMaterialMode mode) {
    switch (mode) {
        case ColorMaterialMode::emission: return "emission";
        case ColorMaterialMode::ambient: return "ambient";
        case ColorMaterialMode::diffuse: return "diffuse";
        case ColorMaterialMode::specular: return "specular";
        case ColorMaterialMode::ambientAndDiffuse: return "ambient_and_diffuse";
    }
    return "?";
}

const char* toString(Face face) {
    switch (face) {
        case Face::front: return "front";
        case Face::back: return "back";
        case Face::frontAndBack: return "front_and_back";
    }
    return "?";
}

}  // namespace glint
