// GL lighting state as plain values: glLight, glMaterial, glLightModel, glColorMaterial.
//
// Mirrors the GL 2.1 state tables (§6.2, tables 6.9–6.11) with GL's defaults. Values are held in
// double; the lighting functions convert them to their scalar type. Range-restricted quantities
// (shininess, spot exponent, spot cutoff, attenuation) are small checked types, so an out-of-range
// value cannot be stored: their constructors throw RangeError, the same check the scene loader
// reports with a file position.
//
// Not modelled: texture state, fog, colour index mode, GL_LIGHT_MODEL_TWO_SIDE for lines/points
// (they always take the front colour, which the renderer handles).
#pragma once

#include <glm/glm.hpp>

#include <array>
#include <stdexcept>
#include <string>

namespace glint {

using Color = glm::dvec4;

// Thrown when a GL-range-restricted value is constructed outside its range.
class RangeError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

// GL_SHININESS and GL_SPOT_EXPONENT: [0, 128] (GL 2.1 §2.14.2, INVALID_VALUE otherwise).
class Exponent {
public:
    constexpr Exponent() = default;
    explicit Exponent(double value);
    [[nodiscard]] constexpr double value() const { return value_; }

private:
    double value_ = 0.0;
};

// GL_SPOT_CUTOFF: [0, 90] or exactly 180.
class SpotCutoff {
public:
    constexpr SpotCutoff() = default;
    explicit SpotCutoff(double degrees);
    [[nodiscard]] constexpr double degrees() const { return degrees_; }
    [[nodiscard]] constexpr bool isOmni() const { return degrees_ == 180.0; }

private:
    double degrees_ = 180.0;
};

// GL_CONSTANT/LINEAR/QUADRATIC_ATTENUATION: each ≥ 0. (All three zero is legal GL and yields
// 1/0; the lighting code guards it, see lighting.h.)
class Attenuation {
public:
    constexpr Attenuation() = default;
    Attenuation(double constant, double linear, double quadratic);
    [[nodiscard]] constexpr double constant() const { return k_[0]; }
    [[nodiscard]] constexpr double linear() const { return k_[1]; }
    [[nodiscard]] constexpr double quadratic() const { return k_[2]; }
    [[nodiscard]] constexpr bool isDefault() const { return k_[0] == 1.0 && k_[1] == 0.0 && k_[2] == 0.0; }

private:
    std::array<double, 3> k_{1.0, 0.0, 0.0};
};

// One light source, in eye coordinates: `positionEye` and `spotDirectionEye` are what glLightfv
// stores after transforming by the modelview in force at the call (GL 2.1 §2.14.2). Use
// `Light::defaults(i)` for GL_LIGHTi's initial state: light 0 has white diffuse and specular,
// lights 1–7 black.
struct Light {
    Color ambient{0.0, 0.0, 0.0, 1.0};
    Color diffuse{0.0, 0.0, 0.0, 1.0};
    Color specular{0.0, 0.0, 0.0, 1.0};
    glm::dvec4 positionEye{0.0, 0.0, 1.0, 0.0};  // w = 0: directional, pointing *towards* the light
    glm::dvec3 spotDirectionEye{0.0, 0.0, -1.0};
    Exponent spotExponent{};
    SpotCutoff spotCutoff{};
    Attenuation attenuation{};

    [[nodiscard]] bool isPositional() const { return positionEye.w != 0.0; }
    [[nodiscard]] static Light defaults(int index);
};

struct Material {
    Color ambient{0.2, 0.2, 0.2, 1.0};
    Color diffuse{0.8, 0.8, 0.8, 1.0};
    Color specular{0.0, 0.0, 0.0, 1.0};
    Color emission{0.0, 0.0, 0.0, 1.0};
    Exponent shininess{};
};

// GL_MAX_LIGHTS: GL 2.1 requires at least 8; the reference and the scene format have exactly 8.
inline constexpr int kMaxLights = 8;

enum class ColorControl { single, separateSpecular };

struct LightModel {
    Color ambient{0.2, 0.2, 0.2, 1.0};
    bool localViewer = false;
    bool twoSide = false;
    ColorControl colorControl = ColorControl::single;
};

enum class Face { front, back, frontAndBack };
enum class ColorMaterialMode { emission, ambient, diffuse, specular, ambientAndDiffuse };

// GL_COLOR_MATERIAL (§2.14.3). `enabled` false is GL's default.
struct ColorMaterial {
    bool enabled = false;
    Face face = Face::frontAndBack;
    ColorMaterialMode mode = ColorMaterialMode::ambientAndDiffuse;
};

// The material a face sees once colour material has replaced the tracked properties with the
// current colour. `face` is the face being lit (front or back).
[[nodiscard]] Material applyColorMaterial(const Material& m, const ColorMaterial& cm, Face face,
                                          const Color& currentColor);

[[nodiscard]] const char* toString(ColorMaterialMode mode);
[[nodiscard]] const char* toString(Face face);

}  // namespace glint
