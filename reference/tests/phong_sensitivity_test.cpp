// pipeline/sensitivity.h's bound on how far errors in a Phong fragment's interpolated normal and
// position can move its colour (phongSensitivity().change), against the colour itself evaluated
// at perturbed inputs: near the highlight's peak (x = n̂·ĥ → 1, where the slope s·x^(s−1) is
// largest and its lever sin θ smallest), for shininess up to 128, with errors of 1e-5, far above
// float rounding, so that the bound's second-order part is checked and not only its slope.
#include "lighting_test_support.h"
#include "pipeline/sensitivity.h"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <vector>

namespace {

using namespace glint;
using glint::test::Rng;

constexpr double kError = 1e-5;  // ‖δn‖ and ‖δp‖
// The colours are evaluated in double (a few dozen roundings of 1.1e-16 at magnitudes ≤ 4): what
// the measured change may exceed the bound by without the bound being wrong.
constexpr double kEvaluationSlack = 1e-13;
constexpr std::array<double, 6> kShininess{0.5, 1, 5, 32, 50, 128};
// The normal's angle from ĥ: the peak itself, the region where the remainder dominates the slope
// (θ ≲ ε), and the flank where s·x^(s−1)·sin θ peaks (θ ≈ 1/√s).
constexpr std::array<double, 9> kAngles{0, 1e-7, 3e-6, 1e-4, 1e-3, 1e-2, 0.088, 0.18, 0.6};
constexpr std::array<double, 3> kNormalLengths{0.5, 1, 3};

struct Scene {
    const char* name;
    std::vector<Light> lights;
    LightModel model;
    Material material;
    Vec3<double> eye;
};

// One directional light under the infinite viewer (only the normal's error counts); one
// positional spot light with attenuation under the local viewer (the position's error turns VP̂,
// VP̂_e and ĥ, and moves the attenuation and the spot factor too).
std::vector<Scene> scenes(double shininess) {
    Material m = test::blackMaterial();
    m.ambient = Color(0.2, 0.1, 0.3, 1);
    m.diffuse = Color(0.6, 0.5, 0.4, 1);
    m.specular = Color(0.9, 0.7, 1.0, 1);
    m.shininess = Exponent(shininess);
    Light directional = test::directionalLight(glm::normalize(glm::dvec3(0.3, 0.4, 1.0)));
    directional.ambient = Color(0.1, 0.1, 0.1, 1);
    directional.diffuse = Color(1, 1, 1, 1);
    directional.specular = Color(1, 1, 1, 1);
    Light spot = test::positionalLight(glm::dvec3(1.0, 1.5, -1.0));
    spot.ambient = Color(0.2, 0.2, 0.2, 1);
    spot.diffuse = Color(1, 0.9, 0.8, 1);
    spot.specular = Color(1, 1, 1, 1);
    spot.attenuation = Attenuation(1.0, 0.3, 0.1);
    spot.spotCutoff = SpotCutoff(60);
    spot.spotExponent = Exponent(8);
    const Vec3<double> eye(0.1, -0.2, -3.0);
    spot.spotDirectionEye = glm::normalize(eye - Vec3<double>(1.0, 1.5, -1.0) + Vec3<double>(0.1, 0.0, 0.05));
    LightModel infinite = test::darkModel();
    LightModel local = test::darkModel();
    local.ambient = Color(0.1, 0.1, 0.1, 1);
    local.localViewer = true;
    return {{"directional, infinite viewer", {directional}, infinite, m, Vec3<double>(0.0, 0.0, -3.0)},
            {"positional spot with attenuation, local viewer", {spot}, local, m, eye}};
}

Vec3<double> colorAt(const Scene& s, const Policy& policy, const Vec3<double>& eye, const Vec3<double>& n) {
    const LitColor<double> c =
        evaluateLighting<double>(eye, safeNormalize(n), s.material, s.model, std::span<const Light>(s.lights), policy);
    return Vec3<double>(c.primary + c.secondary);
}

double maxChannel(const Vec3<double>& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }

// A unit vector orthogonal to u.
Vec3<double> orthogonal(const Vec3<double>& u, Rng& rng) {
    for (;;) {
        const Vec3<double> t = glm::cross(u, rng.unitVector());
        if (glm::length(t) > 0.1) return glm::normalize(t);
    }
}

struct Sweep {
    double worstRatio = 0;       // largest measured change / bound at kError
    int overBound = 0;           // samples at kError whose change exceeds the bound
    int overAtDoubleError = 0;   // samples at 2·kError whose change exceeds the bound for kError
    double changeAtPeak = 0;     // the largest change measured with n̂ = ĥ exactly
    int cases = 0;
};

// Every scene × shininess × angle × normal length, each with random errors of norm kError (and
// 2·kError) in n and in the position, and the normal's error along the direction that lowers x
// fastest.
Sweep sweep(int samples) {
    Rng rng;
    const Policy policy;
    Sweep out;
    for (double s : kShininess) {
        for (const Scene& scene : scenes(s)) {
            const Vec3<double> vp = vpUnit<double>(scene.lights[0], scene.eye);
            const Vec3<double> h = halfVector<double>(vp, vpEye<double>(scene.eye, scene.model.localViewer));
            for (double angle : kAngles) {
                const Vec3<double> axis = orthogonal(h, rng);
                const Vec3<double> unit = std::cos(angle) * h + std::sin(angle) * glm::cross(axis, h);
                for (double length : kNormalLengths) {
                    const Vec3<double> n = length * unit;
                    const double bound = pipeline::phongSensitivity(std::span<const Light>(scene.lights), scene.model,
                                                                    policy, scene.material, scene.eye, unit, length,
                                                                    kError, kError)
                                             .change;
                    const Vec3<double> reference = colorAt(scene, policy, scene.eye, n);
                    // Away from ĥ, in the plane of n̂ and ĥ: the first-order worst case.
                    const Vec3<double> tangent = angle > 0 ? glm::normalize(unit * glm::dot(unit, h) - h) : axis;
                    ++out.cases;
                    for (int k = 0; k < samples + 1; ++k) {
                        const Vec3<double> dn = k == samples ? tangent : rng.unitVector();
                        const Vec3<double> dp = rng.unitVector();
                        for (double scale : {1.0, 2.0}) {
                            const double change = maxChannel(
                                colorAt(scene, policy, scene.eye + scale * kError * dp, n + scale * kError * dn) -
                                reference);
                            if (scale == 2.0) {
                                if (change > bound + kEvaluationSlack) ++out.overAtDoubleError;
                                continue;
                            }
                            if (angle == 0) out.changeAtPeak = std::max(out.changeAtPeak, change);
                            if (bound > 0) out.worstRatio = std::max(out.worstRatio, change / bound);
                            if (change > bound + kEvaluationSlack) {
                                ++out.overBound;
                                UNSCOPED_INFO(scene.name << ", s = " << s << ", θ = " << angle << ", ‖n‖ = " << length
                                                         << ": change " << change << " > bound " << bound);
                            }
                        }
                    }
                }
            }
        }
    }
    return out;
}

}  // namespace

TEST_CASE("reference.phong_sensitivity.bound_holds_for_errors_of_1e-5_near_the_highlight", "[reference]") {
    const Sweep r = sweep(64);
    INFO(r.cases << " cases; largest measured change / bound " << r.worstRatio);
    CHECK(r.overBound == 0);
    // Not loose either: somewhere the errors reach more than half of what it allows.
    CHECK(r.worstRatio > 0.5);
}

// Negative controls. Errors twice as large break the bound for kError, so the sweep can see a
// bound that is too small; and at the peak itself (sin θ = 0, first-order change 0) the colour
// still moves, which a bound with only the first-order term would have missed.
TEST_CASE("reference.phong_sensitivity.errors_twice_the_bound_s_exceed_it", "[reference]") {
    const Sweep r = sweep(64);
    INFO(r.cases << " cases");
    CHECK(r.overAtDoubleError > 0);
    CHECK(r.changeAtPeak > kEvaluationSlack);
}
