// pipeline/sensitivity.h's bound on how far errors in a Phong fragment's interpolated normal and
// position can move its colour (phongSensitivity().change), against the colour itself evaluated
// at perturbed inputs: every corner of the two error boxes (where a linear change is largest) and
// random points inside them, near the highlight's peak (x = n̂·ĥ → 1, where the slope
// s·x^(s−1) is largest and its lever sin θ smallest), for shininess up to 128, with errors of
// about 1e-5 per component, far above float rounding, so that the bound's second-order part is
// checked and not only its slope. The boxes are not cubes, so a bound that mixed up components
// would show.
#include "lighting_test_support.h"
#include "pipeline/sensitivity.h"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <vector>

namespace {

using namespace glint;
using glint::test::Rng;

constexpr double kError = 1e-5;
// Half-widths of the boxes |δn_i| ≤ e_n,i and |δp_i| ≤ e_p,i.
const Vec3<double> kNormalError = kError * Vec3<double>(1.0, 0.6, 1.4);
const Vec3<double> kPositionError = kError * Vec3<double>(0.8, 1.3, 1.0);
// The colours are evaluated in double (a few dozen roundings of 1.1e-16 at magnitudes ≤ 4): what
// the measured change may exceed the bound by without the bound being wrong.
constexpr double kEvaluationSlack = 1e-13;
constexpr std::array<double, 6> kShininess{0.5, 1, 5, 32, 50, 128};
// The normal's angle from ĥ: the peak itself, the region where the remainder dominates the slope
// (θ ≲ ε), and the flank where s·x^(s−1)·sin θ peaks (θ ≈ 1/√s).
constexpr std::array<double, 9> kAngles{0, 1e-7, 3e-6, 1e-4, 1e-3, 1e-2, 0.088, 0.18, 0.6};
constexpr std::array<double, 3> kNormalLengths{0.5, 1, 3};
constexpr int kInteriorSamples = 16;

struct Scene {
    const char* name;
    std::vector<Light> lights;
    LightModel model;
    Material material;
    Vec3<double> eye;
};

Light coloured(Light l, const Color& ambient, const Color& diffuse, const Color& specular) {
    l.ambient = ambient;
    l.diffuse = diffuse;
    l.specular = specular;
    return l;
}

// A directional light under the infinite viewer (only the normal's error counts, every term
// through the shared slope G); a positional spot light with attenuation under the local viewer
// (the position's error turns VP̂, VP̂_e and ĥ and moves the attenuation and the spot factor: the
// interval products); a positional light without attenuation, under the infinite and under the
// local viewer (G, with VP̂ and ĥ moving); three directional lights of different colours and
// directions, whose pulls on the normal partly cancel in each channel. The directional light once
// more on a material with only a specular term.
std::vector<Scene> scenes(double shininess) {
    Material m = test::blackMaterial();
    m.ambient = Color(0.2, 0.1, 0.3, 1);
    m.diffuse = Color(0.6, 0.5, 0.4, 1);
    m.specular = Color(0.9, 0.7, 1.0, 1);
    m.shininess = Exponent(shininess);
    const Color white(1, 1, 1, 1), grey(0.1, 0.1, 0.1, 1);
    const Light directional =
        coloured(test::directionalLight(glm::normalize(glm::dvec3(0.3, 0.4, 1.0))), grey, white, white);
    Light spot = coloured(test::positionalLight(glm::dvec3(1.0, 1.5, -1.0)), Color(0.2, 0.2, 0.2, 1),
                          Color(1, 0.9, 0.8, 1), white);
    spot.attenuation = Attenuation(1.0, 0.3, 0.1);
    spot.spotCutoff = SpotCutoff(60);
    spot.spotExponent = Exponent(8);
    const Vec3<double> eye(0.1, -0.2, -3.0);
    spot.spotDirectionEye = glm::normalize(eye - Vec3<double>(1.0, 1.5, -1.0) + Vec3<double>(0.1, 0.0, 0.05));
    const Light near = coloured(test::positionalLight(glm::dvec3(0.5, 0.5, -1.2)), grey, Color(0.2, 0.8, 0.3, 1),
                                Color(0.6, 0.6, 0.6, 1));
    const std::vector<Light> three{
        coloured(test::directionalLight(glm::normalize(glm::dvec3(1.0, 0.0, 1.0))), grey, Color(0.3, 0, 0, 1),
                 Color(0.4, 0, 0, 1)),
        coloured(test::directionalLight(glm::normalize(glm::dvec3(-1.0, 0.2, 1.0))), grey, Color(0, 0.3, 0.1, 1),
                 Color(0, 0.5, 0, 1)),
        coloured(test::directionalLight(glm::normalize(glm::dvec3(0.1, -1.0, 0.7))), grey, Color(0.2, 0.2, 0.3, 1),
                 Color(0, 0, 0.3, 1))};
    LightModel infinite = test::darkModel();
    LightModel local = test::darkModel();
    local.ambient = Color(0.1, 0.1, 0.1, 1);
    local.localViewer = true;
    // Without diffuse, nothing first-order is left at ĥ's peak to cover the specular's fall there.
    Material specularOnly = m;
    specularOnly.ambient = Color(0, 0, 0, 1);
    specularOnly.diffuse = Color(0, 0, 0, 1);
    return {{"directional, infinite viewer", {directional}, infinite, m, Vec3<double>(0.0, 0.0, -3.0)},
            {"directional, infinite viewer, specular only", {directional}, infinite, specularOnly,
             Vec3<double>(0.0, 0.0, -3.0)},
            {"positional spot with attenuation, local viewer", {spot}, local, m, eye},
            {"positional, infinite viewer", {near}, infinite, m, eye},
            {"positional, local viewer", {near}, local, m, eye},
            {"three directional lights, infinite viewer", three, infinite, m, Vec3<double>(0.0, 0.0, -3.0)}};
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

// Corner k (0..7) of the box of half-widths e: each component at +e_i or −e_i.
Vec3<double> corner(int k, const Vec3<double>& e) {
    return {(k & 1) ? e.x : -e.x, (k & 2) ? e.y : -e.y, (k & 4) ? e.z : -e.z};
}

Vec3<double> inside(Rng& rng, const Vec3<double>& e) {
    return {rng.uniform(-e.x, e.x), rng.uniform(-e.y, e.y), rng.uniform(-e.z, e.z)};
}

struct Sweep {
    double worstRatio = 0;       // largest measured change / bound inside the boxes
    int overBound = 0;           // samples inside the boxes whose change exceeds the bound
    int overAtDoubleError = 0;   // samples in boxes twice as wide whose change exceeds the bound
    double changeAtPeak = 0;     // the largest change measured with n̂ = ĥ exactly
    int cases = 0;
    std::vector<double> worstRatioPerScene;
};

// Every scene × shininess × angle × normal length: the 64 pairs of corners of the two boxes, and
// random points inside them; and the same at twice the boxes' widths.
Sweep sweep() {
    Rng rng;
    const Policy policy;
    Sweep out;
    for (double s : kShininess) {
        const std::vector<Scene> all = scenes(s);
        out.worstRatioPerScene.resize(all.size());
        for (std::size_t si = 0; si < all.size(); ++si) {
            const Scene& scene = all[si];
            const Vec3<double> vp = vpUnit<double>(scene.lights[0], scene.eye);
            const Vec3<double> h = halfVector<double>(vp, vpEye<double>(scene.eye, scene.model.localViewer));
            for (double angle : kAngles) {
                const Vec3<double> axis = orthogonal(h, rng);
                const Vec3<double> unit = std::cos(angle) * h + std::sin(angle) * glm::cross(axis, h);
                for (double length : kNormalLengths) {
                    const Vec3<double> n = length * unit;
                    const double bound = pipeline::phongSensitivity(std::span<const Light>(scene.lights), scene.model,
                                                                    policy, scene.material, scene.eye, unit, length,
                                                                    kNormalError, kPositionError)
                                             .change;
                    const Vec3<double> reference = colorAt(scene, policy, scene.eye, n);
                    ++out.cases;
                    for (int k = 0; k < 64 + kInteriorSamples; ++k) {
                        for (double scale : {1.0, 2.0}) {
                            const Vec3<double> dn = k < 64 ? corner(k % 8, scale * kNormalError)
                                                           : inside(rng, scale * kNormalError);
                            const Vec3<double> dp = k < 64 ? corner(k / 8, scale * kPositionError)
                                                           : inside(rng, scale * kPositionError);
                            const double change = maxChannel(colorAt(scene, policy, scene.eye + dp, n + dn) - reference);
                            if (scale == 2.0) {
                                if (change > bound + kEvaluationSlack) ++out.overAtDoubleError;
                                continue;
                            }
                            if (angle == 0) out.changeAtPeak = std::max(out.changeAtPeak, change);
                            if (bound > 0) {
                                out.worstRatio = std::max(out.worstRatio, change / bound);
                                out.worstRatioPerScene[si] = std::max(out.worstRatioPerScene[si], change / bound);
                            }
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

TEST_CASE("reference.phong_sensitivity.bound_holds_for_errors_in_their_boxes_near_the_highlight", "[reference]") {
    const Sweep r = sweep();
    INFO(r.cases << " cases; largest measured change / bound " << r.worstRatio);
    CHECK(r.overBound == 0);
    // Not loose either: in every scene some corner of the boxes reaches 90 % of what it allows
    // (the bound is exact to first order; an isotropic one, ‖e‖₂ times the slope's length, stays
    // below that wherever the slope is not along the box's diagonal).
    for (std::size_t i = 0; i < r.worstRatioPerScene.size(); ++i) {
        CAPTURE(i, r.worstRatioPerScene[i]);
        CHECK(r.worstRatioPerScene[i] > 0.9);
    }
}

// Negative controls. Errors twice as large break the bound for the boxes, so the sweep can see a
// bound that is too small; and at the peak itself (sin θ = 0, first-order change 0) the colour
// still moves, which a bound with only the first-order term would have missed.
TEST_CASE("reference.phong_sensitivity.errors_twice_the_boxes_exceed_it", "[reference]") {
    const Sweep r = sweep();
    INFO(r.cases << " cases");
    CHECK(r.overAtDoubleError > 0);
    CHECK(r.changeAtPeak > kEvaluationSlack);
}
