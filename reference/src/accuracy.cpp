// The accuracy study renderer (accuracy.h): one knob at a time replaces one ingredient of the
// reference's lighting and shading; the lighting itself is lighting.h's sumOverLights().
#include "glint/reference/accuracy.h"

#include "glint/reference/geometry.h"
#include "glint/reference/lighting.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace glint {
namespace {

// --- The approximations --------------------------------------------------------------------------

// 1/√x by the bit trick (Lomont's analysis of 0x5f3759df); optionally one Newton step
// y ← y(3/2 − x·y²/2). Always in float: the approximation's own accuracy is what is measured.
float fastRsqrt(float x, bool newton) {
    float y = std::bit_cast<float>(0x5f3759dfu - (std::bit_cast<std::uint32_t>(x) >> 1));
    if (newton) y = y * (1.5f - 0.5f * x * y * y);
    return y;
}

template <class T> Vec3<T> normalizeBy(const Vec3<T>& v, Normalization m) {
    if (m == Normalization::fastRsqrt || m == Normalization::fastRsqrtNewton) {
        const T d = glm::dot(v, v);
        if (!(d > T(0))) return Vec3<T>(T(0));
        return v * T(fastRsqrt(float(d), m == Normalization::fastRsqrtNewton));
    }
    return safeNormalize(v);
}

// log2 and exp2 from polynomials in float, as llvmpipe builds pow (lp_bld_arit.c): x = m·2^e with
// m ∈ [1, 2), log2 m = 2/ln2·(t + t³/3 + t⁵/5 + t⁷/7), t = (m − 1)/(m + 1) ≤ 1/3; exp2 y = 2^⌊y⌋ ·
// √2·e^{(f − 1/2) ln 2}, f = y − ⌊y⌋, by a degree-6 Taylor polynomial on |f − 1/2| ≤ 1/2.
float polyLog2(float x) {
    int e = 0;
    const float m = 2.0f * std::frexp(x, &e);  // [1, 2)
    const float t = (m - 1.0f) / (m + 1.0f), t2 = t * t;
    const float series = t * (1.0f + t2 * (1.0f / 3 + t2 * (1.0f / 5 + t2 * (1.0f / 7))));
    return float(e - 1) + 2.8853900817779268f * series;  // 2/ln 2
}
float polyExp2(float y) {
    if (y < -126.0f) return 0.0f;
    const float fl = std::floor(y);
    const float u = (y - fl - 0.5f) * 0.6931471805599453f;
    const float p = 1 + u * (1 + u * (0.5f + u * (1.0f / 6 + u * (1.0f / 24 + u * (1.0f / 120 + u * (1.0f / 720))))));
    return std::ldexp(1.4142135623730951f * p, int(fl));
}

// The 256-entry table of classic Mesa's tnl (t_vb_lighttmp.h / light.c): x^s at x = k/255,
// linear interpolation between entries, the exact pow for x ≥ 1.
struct ShineTable {
    std::array<double, 256> tab{};
    explicit ShineTable(double s) {
        for (int k = 0; k < 256; ++k) {
            const double t = std::pow(k / 255.0, s);
            tab[std::size_t(k)] = t > 1e-20 ? t : 0.0;
        }
    }
    template <class T> T operator()(T x) const {
        const double f = double(x) * 255.0;
        const int k = int(f);
        if (k >= 255) return T(tab[255]);
        return T(tab[std::size_t(k)] + (f - k) * (tab[std::size_t(k) + 1] - tab[std::size_t(k)]));
    }
};

// The study's arithmetic for lighting.h's sumOverLights(): its normalization of VP, VP_e and ĥ
// and its pow, each the reference's own unless the configuration replaces it.
struct StudyArithmetic {
    Normalization normalization = Normalization::exact;  // `none` is exact here: only n stays unnormalized
    PowMethod method = PowMethod::stdPow;
    const ShineTable* table = nullptr;

    template <class T> Vec3<T> normalize(const Vec3<T>& v) const { return normalizeBy(v, normalization); }
    template <class T> T pow(T x, T s, const Policy& policy) const {
        if (s == T(0)) return lightingPow(x, s, policy);
        switch (method) {
            case PowMethod::stdPow: return lightingPow(x, s, policy);
            case PowMethod::exp2Log2: return x > T(0) ? T(polyExp2(float(s) * polyLog2(float(x)))) : T(0);
            case PowMethod::table256: return (*table)(x);
            case PowMethod::schlick: return x / (s - s * x + x);
        }
        return T(0);
    }
};

template <class T> struct Ctx {
    LightModel model;
    std::vector<Light> lights;
    std::vector<LightInputs<T>> lightInputs;
    MaterialInputs<T> material;  // the batch's front material
    Policy policy;
    StudyArithmetic arithmetic;
    bool baselineTerms = true;  // exact normalization and std::pow: lighting.h as it is
};

// The lit colour at eye position `pos` with normal `n`. `given`: VP_i and VP_e as interpolated
// from the vertices (normalized by the loop), or null to compute them at `pos`.
template <class T>
LitColor<T> shade(const Ctx<T>& c, const Vec3<T>& pos, const Vec3<T>& n, const GivenVectors<T>* given) {
    const LitColor<T> lit =
        c.baselineTerms
            ? sumOverLights<T>(c.lightInputs, c.material, pos, n, c.model, c.policy, ExactArithmetic{}, given)
            : sumOverLights<T>(c.lightInputs, c.material, pos, n, c.model, c.policy, c.arithmetic, given);
    return {clampColor(lit.primary), clampColor(lit.secondary)};
}

template <class T> struct SV {
    double x = 0, y = 0, z = 0, invW = 0;
    Vec3<T> pos{T(0)}, n{T(0)}, vpe{T(0)};
    std::array<Vec3<T>, kMaxLights> vp{};
    Vec4<T> color{T(0)};
};

template <class T> LitImage renderT(const SceneDesc& sceneIn, const AccuracyConfig& cfg) {
    SceneDesc scene = sceneIn;
    if (scene.objects.size() != 1 || !scene.objects[0].surface)
        throw std::invalid_argument("study: the scene must have exactly one surface object");
    scene.objects[0].surface->segments = {cfg.segments, std::max(3, cfg.segments / 2)};
    const ExpandedScene ex = expandScene(scene);
    const ShineTable table(scene.frontMaterial.shininess.value());
    Ctx<T> c;
    c.model = scene.lightModel;
    c.model.localViewer = cfg.localViewer;
    c.lights = ex.lightsEye;
    c.arithmetic.normalization = cfg.normalization == Normalization::none ? Normalization::exact : cfg.normalization;
    c.arithmetic.method = cfg.pow;
    c.arithmetic.table = &table;
    c.baselineTerms = c.arithmetic.normalization == Normalization::exact && cfg.pow == PowMethod::stdPow;
    for (const Light& l : c.lights) c.lightInputs.push_back(lightInputs<T>(l, c.model, c.arithmetic));
    const int W = scene.width, H = scene.height;
    LitImage out;
    out.width = W;
    out.height = H;
    out.color.assign(std::size_t(W) * std::size_t(H), glm::dvec4(scene.background));
    out.covered.assign(out.color.size(), 0);
    std::vector<double> depth(out.color.size(), std::numeric_limits<double>::infinity());
    const bool phong = cfg.frequency == Frequency::phong;
    const Normalization nm = cfg.normalization;

    for (const DrawBatch& b : ex.batches) {
        c.material = materialInputs<T>(b.front, c.model, c.lightInputs);
        const Mat3<T> normalMat = normalMatrix<T>(b.modelview);
        std::vector<SV<T>> vs(b.vertices.size());
        for (std::size_t i = 0; i < vs.size(); ++i) {
            const glm::dvec4 eye = b.modelview * glm::dvec4(b.vertices[i].position, 1.0);
            const glm::dvec4 clip = ex.projection * eye;
            if (!(clip.w > 0)) throw std::invalid_argument("study: geometry behind the eye");
            SV<T>& v = vs[i];
            v.invW = 1 / clip.w;
            v.x = (clip.x * v.invW + 1) * W / 2;
            v.y = (clip.y * v.invW + 1) * H / 2;
            v.z = (clip.z * v.invW + 1) / 2;
            v.pos = Vec3<T>(T(eye.x / eye.w), T(eye.y / eye.w), T(eye.z / eye.w));
            v.n = normalMat * vec3Of<T>(b.vertices[i].normal);
            if (phong) {
                for (std::size_t l = 0; l < c.lights.size(); ++l) v.vp[l] = vpUnit(c.lights[l], v.pos, c.arithmetic);
                v.vpe = vpEye(v.pos, cfg.localViewer, c.arithmetic);
            } else {
                v.color = shade<T>(c, v.pos, v.n, nullptr).primary;
            }
        }
        if (b.primitive != Primitive::triangles) throw std::invalid_argument("study: expected triangles");
        for (std::size_t t = 0; t + 2 < vs.size(); t += 3) {
            const SV<T>* tri[3] = {&vs[t], &vs[t + 1], &vs[t + 2]};
            const double area = (tri[1]->x - tri[0]->x) * (tri[2]->y - tri[0]->y) - (tri[2]->x - tri[0]->x) * (tri[1]->y - tri[0]->y);
            if (!(area > 0)) continue;  // a closed surface: its back faces are hidden anyway
            const int x0 = std::max(0, int(std::floor(std::min({tri[0]->x, tri[1]->x, tri[2]->x}))));
            const int x1 = std::min(W - 1, int(std::ceil(std::max({tri[0]->x, tri[1]->x, tri[2]->x}))));
            const int y0 = std::max(0, int(std::floor(std::min({tri[0]->y, tri[1]->y, tri[2]->y}))));
            const int y1 = std::min(H - 1, int(std::ceil(std::max({tri[0]->y, tri[1]->y, tri[2]->y}))));
            for (int py = y0; py <= y1; ++py) {
                for (int px = x0; px <= x1; ++px) {
                    const double cx = px + 0.5, cy = py + 0.5;
                    std::array<double, 3> l{};
                    bool inside = true;
                    for (int k = 0; k < 3; ++k) {
                        const SV<T>& a = *tri[(k + 1) % 3];
                        const SV<T>& bb = *tri[(k + 2) % 3];
                        l[std::size_t(k)] = ((bb.x - a.x) * (cy - a.y) - (bb.y - a.y) * (cx - a.x)) / area;
                        inside = inside && l[std::size_t(k)] >= 0;
                    }
                    if (!inside) continue;
                    const std::size_t idx = std::size_t(py) * std::size_t(W) + std::size_t(px);
                    const double z = l[0] * tri[0]->z + l[1] * tri[1]->z + l[2] * tri[2]->z;
                    if (!(z < depth[idx])) continue;
                    depth[idx] = z;
                    std::array<T, 3> mu{T(l[0]), T(l[1]), T(l[2])};
                    if (cfg.perspectiveCorrect) {
                        double sum = 0;
                        std::array<double, 3> m{};
                        for (std::size_t k = 0; k < 3; ++k) sum += (m[k] = l[k] * tri[k]->invW);
                        for (std::size_t k = 0; k < 3; ++k) mu[k] = T(m[k] / sum);
                    }
                    Vec4<T> color;
                    if (cfg.frequency == Frequency::flat) {
                        color = tri[2]->color;  // the provoking (last) vertex
                    } else if (cfg.frequency == Frequency::gouraud) {
                        color = mu[0] * tri[0]->color + mu[1] * tri[1]->color + mu[2] * tri[2]->color;
                    } else {
                        const Vec3<T> pos = mu[0] * tri[0]->pos + mu[1] * tri[1]->pos + mu[2] * tri[2]->pos;
                        Vec3<T> n = mu[0] * tri[0]->n + mu[1] * tri[1]->n + mu[2] * tri[2]->n;
                        if (nm != Normalization::none) n = normalizeBy(n, nm);
                        if (cfg.interpolatedVectors) {
                            std::array<Vec3<T>, kMaxLights> vp{};
                            for (std::size_t li = 0; li < c.lights.size(); ++li)
                                vp[li] = mu[0] * tri[0]->vp[li] + mu[1] * tri[1]->vp[li] + mu[2] * tri[2]->vp[li];
                            const Vec3<T> vpe = mu[0] * tri[0]->vpe + mu[1] * tri[1]->vpe + mu[2] * tri[2]->vpe;
                            const GivenVectors<T> given{vp.data(), &vpe};
                            color = shade<T>(c, pos, n, &given).primary;
                        } else {
                            color = colorSum(shade<T>(c, pos, n, nullptr), true);
                        }
                    }
                    color = clampColor(color);
                    out.color[idx] = glm::dvec4(double(color.x), double(color.y), double(color.z), double(color.w));
                    out.covered[idx] = 1;
                }
            }
        }
    }
    return out;
}

template <class T>
LongImage shadeSamplesT(const SurfaceSamples& sm, Normalization normalization, PowMethod pow) {
    const ShineTable table(sm.material.shininess.value());
    Ctx<T> c;
    c.model = sm.model;
    c.lights = sm.lights;
    c.arithmetic.normalization = normalization == Normalization::none ? Normalization::exact : normalization;
    c.arithmetic.method = pow;
    c.arithmetic.table = &table;
    c.baselineTerms = c.arithmetic.normalization == Normalization::exact && pow == PowMethod::stdPow;
    for (const Light& l : c.lights) c.lightInputs.push_back(lightInputs<T>(l, c.model, c.arithmetic));
    c.material = materialInputs<T>(sm.material, c.model, c.lightInputs);
    LongImage out;
    out.width = sm.width;
    out.height = sm.height;
    out.covered = sm.covered;
    out.color.assign(sm.covered.size(), Vec4<long double>(sm.background));
    for (std::size_t i = 0; i < sm.covered.size(); ++i) {
        if (!sm.covered[i]) continue;
        const Vec3<T> pos(T(sm.position[i].x), T(sm.position[i].y), T(sm.position[i].z));
        Vec3<T> n(T(sm.normal[i].x), T(sm.normal[i].y), T(sm.normal[i].z));
        if (c.arithmetic.normalization != Normalization::exact) n = normalizeBy(n, c.arithmetic.normalization);
        const Vec4<T> color = colorSum(shade<T>(c, pos, n, nullptr), true);
        out.color[i] = Vec4<long double>(color);
    }
    return out;
}

}  // namespace

LongImage shadeSamples(const SurfaceSamples& samples, Precision precision, Normalization normalization, PowMethod pow) {
    switch (precision) {
        case Precision::float32: return shadeSamplesT<float>(samples, normalization, pow);
        case Precision::float64: return shadeSamplesT<double>(samples, normalization, pow);
        case Precision::float80: return shadeSamplesT<long double>(samples, normalization, pow);
    }
    return {};
}

double studyPow(PowMethod method, double x, double s) {
    const ShineTable table(s);
    StudyArithmetic a;
    a.method = method;
    a.table = &table;
    return a.pow<double>(x, s, Policy{});
}

float studyRsqrt(float x, bool newton) { return fastRsqrt(x, newton); }

KnobStudy::KnobStudy(const SceneDesc& scene)
    : scene_(scene), samples_(castSurface(scene)), rayCast_(shadeTruth(samples_)), extended_(renderTruthExtended(samples_)) {
    AccuracyConfig geometry;  // the baseline's geometry in exact arithmetic
    geometry.precision = Precision::float80;
    mesh_ = renderStudy(scene_, geometry);
}

ErrorStats KnobStudy::error(const IsolatedKnob& knob) const {
    AccuracyConfig exact = knob.config;
    exact.precision = Precision::float80;
    switch (knob.truth) {
        case KnobTruth::extended:
            return compareToTruth(shadeSamples(samples_, knob.shadedIn, knob.config.normalization, knob.config.pow), extended_);
        case KnobTruth::rayCast: return compareToTruth(renderStudy(scene_, exact), rayCast_);
        case KnobTruth::mesh: return compareToTruth(renderStudy(scene_, exact), mesh_);
    }
    return {};
}

std::vector<IsolatedKnob> isolatedKnobs() {
    const std::vector<AccuracyConfig> configs = studyConfigs();
    auto config = [&](const std::string& name) {
        for (const AccuracyConfig& c : configs)
            if (c.name == name) return c;
        throw std::logic_error("isolatedKnobs: no study configuration " + name);
    };
    std::vector<IsolatedKnob> out;
    auto add = [&](std::string family, std::string name, const std::string& configName, KnobTruth truth,
                   Precision shadedIn = Precision::float80) {
        out.push_back({std::move(family), std::move(name), config(configName), truth, shadedIn});
    };
    add("precision", "baseline", "baseline", KnobTruth::extended, Precision::float32);
    add("precision", "double", "double", KnobTruth::extended, Precision::float64);
    add("precision", "long double", "long double", KnobTruth::extended, Precision::float80);
    add("pow", "std::pow", "baseline", KnobTruth::extended);
    add("pow", "pow exp2/log2", "pow exp2/log2", KnobTruth::extended);
    add("pow", "pow table256", "pow table256", KnobTruth::extended);
    add("pow", "pow schlick", "pow schlick", KnobTruth::extended);
    add("normalize", "rsqrt", "rsqrt", KnobTruth::extended);
    add("normalize", "rsqrt+newton", "rsqrt+newton", KnobTruth::extended);
    add("normalize", "no renormalize", "no renormalize", KnobTruth::mesh);
    add("frequency", "flat", "flat", KnobTruth::mesh);
    add("frequency", "gouraud", "gouraud", KnobTruth::mesh);
    for (int seg : {8, 16, 32, 64, 128, 256})
        add("tessellation", "segments " + std::to_string(seg), seg == 64 ? "baseline" : "segments " + std::to_string(seg),
            KnobTruth::rayCast);
    add("interpolation", "linear interp", "linear interp", KnobTruth::mesh);
    add("interpolation", "interp vectors", "interp vectors", KnobTruth::mesh);
    add("viewer", "infinite viewer", "infinite viewer", KnobTruth::mesh);
    return out;
}

LitImage renderStudy(const SceneDesc& scene, const AccuracyConfig& config) {
    switch (config.precision) {
        case Precision::float32: return renderT<float>(scene, config);
        case Precision::float64: return renderT<double>(scene, config);
        case Precision::float80: return renderT<long double>(scene, config);
    }
    return {};
}

std::vector<AccuracyConfig> studyConfigs() {
    std::vector<AccuracyConfig> out;
    const AccuracyConfig base;
    out.push_back(base);
    auto vary = [&](std::string name, auto change) {
        AccuracyConfig c = base;
        c.name = std::move(name);
        change(c);
        out.push_back(c);
    };
    vary("double", [](AccuracyConfig& c) { c.precision = Precision::float64; });
    vary("long double", [](AccuracyConfig& c) { c.precision = Precision::float80; });
    vary("rsqrt", [](AccuracyConfig& c) { c.normalization = Normalization::fastRsqrt; });
    vary("rsqrt+newton", [](AccuracyConfig& c) { c.normalization = Normalization::fastRsqrtNewton; });
    vary("no renormalize", [](AccuracyConfig& c) { c.normalization = Normalization::none; });
    vary("pow exp2/log2", [](AccuracyConfig& c) { c.pow = PowMethod::exp2Log2; });
    vary("pow table256", [](AccuracyConfig& c) { c.pow = PowMethod::table256; });
    vary("pow schlick", [](AccuracyConfig& c) { c.pow = PowMethod::schlick; });
    vary("flat", [](AccuracyConfig& c) { c.frequency = Frequency::flat; });
    vary("gouraud", [](AccuracyConfig& c) { c.frequency = Frequency::gouraud; });
    for (int seg : {8, 16, 32, 128, 256})
        vary("segments " + std::to_string(seg), [seg](AccuracyConfig& c) { c.segments = seg; });
    vary("linear interp", [](AccuracyConfig& c) { c.perspectiveCorrect = false; });
    vary("infinite viewer", [](AccuracyConfig& c) { c.localViewer = false; });
    vary("interp vectors", [](AccuracyConfig& c) { c.interpolatedVectors = true; });
    // Combinations: what a fast fixed-function pipeline does, and the costliest accurate one.
    vary("gouraud 16 seg inf viewer", [](AccuracyConfig& c) {
        c.frequency = Frequency::gouraud; c.segments = 16; c.localViewer = false; });
    vary("gouraud 256 seg", [](AccuracyConfig& c) { c.frequency = Frequency::gouraud; c.segments = 256; });
    vary("fast phong (rsqrt, schlick, interp vectors)", [](AccuracyConfig& c) {
        c.normalization = Normalization::fastRsqrt; c.pow = PowMethod::schlick; c.interpolatedVectors = true; });
    vary("llvmpipe-like gouraud (exp2/log2)", [](AccuracyConfig& c) {
        c.frequency = Frequency::gouraud; c.pow = PowMethod::exp2Log2; });
    // Precision once tessellation error is small: double at 256 segments. (Long double gives the
    // same error there, 0.0126 LSB, at 2.8 times float's frame time, so the study leaves it out.)
    vary("double phong 256 seg", [](AccuracyConfig& c) { c.precision = Precision::float64; c.segments = 256; });
    vary("double phong 128 seg rsqrt+newton", [](AccuracyConfig& c) {
        c.precision = Precision::float64; c.segments = 128; c.normalization = Normalization::fastRsqrtNewton; });
    return out;
}

std::vector<StudySceneSpec> studyScenes(int size) {
    std::vector<StudySceneSpec> out;
    for (SurfaceKind k : {SurfaceKind::sphere, SurfaceKind::torus})
        for (int lights : {1, 8})
            for (double s : {10.0, 128.0}) out.push_back({k, lights, s, size});
    return out;
}

std::string studySceneName(const StudySceneSpec& spec) {
    return std::string(spec.surface == SurfaceKind::sphere ? "sphere" : "torus") + "/" + std::to_string(spec.lights) +
           (spec.lights == 1 ? " light/s=" : " lights/s=") + std::to_string(int(spec.shininess));
}

SceneDesc studyScene(const StudySceneSpec& spec) {
    SceneDesc s;
    s.width = s.height = spec.size;
    s.camera.projection = Camera::Projection::perspective;
    s.camera.params = {40, 1, 10, 0, 0, 0};
    s.camera.lookAt = true;
    s.camera.eye = {0, 0, 3};
    s.camera.center = {0, 0, 0};
    s.lightModel.ambient = Color(0.1, 0.1, 0.1, 1);
    s.lightModel.localViewer = true;
    s.frontMaterial.ambient = Color(0.2, 0.2, 0.2, 1);
    s.frontMaterial.diffuse = Color(0.7, 0.5, 0.3, 1);
    s.frontMaterial.specular = Color(0.8, 0.8, 0.8, 1);
    s.frontMaterial.shininess = Exponent(spec.shininess);
    s.backMaterial = s.frontMaterial;
    // Positional lights near the object, so that VP, VP_e and ĥ vary across it; 8 lights share
    // the intensity of one so that the sum stays mostly below saturation.
    const double share = 1.0 / spec.lights;
    for (int i = 0; i < spec.lights; ++i) {
        LightDesc l;
        l.light = Light::defaults(0);
        const double a = 2 * 3.14159265358979 * i / spec.lights;
        l.position = spec.lights == 1 ? glm::dvec4(1.2, 1.5, 1.0, 1)
                                               : glm::dvec4(1.6 * std::cos(a), 1.6 * std::sin(a), 0.8 + 0.2 * (i % 3), 1);
        l.light.diffuse = Color(glm::dvec3(0.9 * share), 1);
        l.light.specular = Color(glm::dvec3(std::min(1.0, 2.0 * share)), 1);
        l.space = LightSpace::world;
        s.lights.push_back(l);
    }
    ObjectDesc o;
    SurfaceDesc surf;
    surf.kind = spec.surface;
    surf.radius = 0.9;
    surf.majorRadius = 0.65;
    surf.minorRadius = 0.3;
    o.surface = surf;
    o.normalSource = NormalSource::parametric;
    if (spec.surface == SurfaceKind::torus) o.transform.push_back({TransformOp::Kind::rotate, {1, 0, 0}, -60});
    s.objects.push_back(o);
    return s;
}

}  // namespace glint
