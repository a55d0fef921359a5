// The accuracy study's knobs in isolation (accuracy.h's KnobStudy): the precisions come out in
// their order, each approximation within its own known bound (and near it: the measurement sees
// the approximation), and the isolated truths agree with the end-to-end one where the knob is
// exact. Small images (32×32): properties, never timings.
#include "glint/reference/accuracy.h"
#include "glint/reference/truth.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

using namespace glint;

namespace {

const IsolatedKnob& knob(const std::vector<IsolatedKnob>& knobs, const std::string& name) {
    const auto it = std::find_if(knobs.begin(), knobs.end(), [&](const IsolatedKnob& k) { return k.name == name; });
    REQUIRE(it != knobs.end());
    return *it;
}

}  // namespace

TEST_CASE("reference.accuracy.isolated_precision_float_above_double_above_long_double", "[unit]") {
    const std::vector<IsolatedKnob> knobs = isolatedKnobs();
    for (const StudySceneSpec& spec : {StudySceneSpec{SurfaceKind::sphere, 1, 128, 32}, StudySceneSpec{SurfaceKind::torus, 8, 10, 32}}) {
        const KnobStudy study(studyScene(spec));
        const ErrorStats f = study.error(knob(knobs, "baseline")), d = study.error(knob(knobs, "double")),
                         l = study.error(knob(knobs, "long double"));
        CAPTURE(studySceneName(spec), f.meanLsb, d.meanLsb, l.meanLsb, f.maxRelative, d.maxRelative, l.maxRelative);
        REQUIRE(l.compared > 100);
        // Each step of precision by at least a factor of its extra bits' worth, less a margin:
        // float → double is 2^29 ≈ 5e8, double → long double 2^11 = 2048.
        CHECK(f.meanLsb > 1e5 * d.meanLsb);
        CHECK(d.meanLsb > 100 * l.meanLsb);
        CHECK(l.meanLsb > 0);
        CHECK(f.maxRelative > d.maxRelative);
        CHECK(d.maxRelative > l.maxRelative);
        // And each near its unit roundoff: float's relative error within a few 2^-24, long
        // double's within a few 2^-64 (the lighting is a short sum of well-conditioned terms but
        // for (n·ĥ)^s, which multiplies n·ĥ's relative error by s).
        CHECK(f.maxRelative < spec.shininess * 16 * std::ldexp(1.0, -24));
        CHECK(l.maxRelative < spec.shininess * 16 * std::ldexp(1.0, -64));
    }
}

TEST_CASE("reference.accuracy.isolated_truth_agrees_with_end_to_end_where_the_knob_is_exact", "[unit]") {
    const SceneDesc scene = studyScene({SurfaceKind::torus, 8, 128, 32});
    const KnobStudy study(scene);
    const LitImage endToEnd = renderTruth(scene);
    // The arithmetic path with every knob exact, in long double, is the end-to-end truth to the bit.
    const LongImage exact = shadeSamples(study.samples(), Precision::float80, Normalization::exact, PowMethod::stdPow);
    std::size_t covered = 0, differing = 0;
    for (std::size_t i = 0; i < endToEnd.color.size(); ++i) {
        REQUIRE(exact.covered[i] == endToEnd.covered[i]);
        covered += endToEnd.covered[i];
        for (int c = 0; c < 4; ++c) differing += double(exact.color[i][c]) != endToEnd.color[i][c] ? 1 : 0;
    }
    CHECK(covered > 100);
    CHECK(differing == 0);
    // The extended truth and the long double one differ by long double's rounding only.
    LongImage ld;
    ld.width = endToEnd.width;
    ld.height = endToEnd.height;
    ld.covered = endToEnd.covered;
    for (const glm::dvec4& c : endToEnd.color) ld.color.emplace_back(c);
    const ErrorStats e = compareToTruth(ld, study.extendedTruth());
    CAPTURE(e.maxLsb, e.maxRelative);
    CHECK(e.maxRelative < 1e-15);  // double's rounding of the long double colour, 2^-53 ≈ 1.1e-16
    CHECK(e.coverageMismatch == 0);
    // The tessellation row at the baseline's 64 segments is the end-to-end long double
    // configuration: the same mesh in the same arithmetic against the same truth.
    const std::vector<IsolatedKnob> knobs = isolatedKnobs();
    AccuracyConfig longDouble;
    longDouble.precision = Precision::float80;
    const ErrorStats row = study.error(knob(knobs, "segments 64"));
    const ErrorStats configuration = compareToTruth(renderStudy(scene, longDouble), endToEnd);
    CHECK(row.meanLsb == configuration.meanLsb);
    CHECK(row.maxLsb == configuration.maxLsb);
    CHECK(row.meanLsb > 0.01);  // tessellation is what the end-to-end table mostly measures
    // A knob measured against the mesh truth is zero when it is the baseline's own value: the
    // same triangles in the same arithmetic.
    IsolatedKnob same = knob(knobs, "gouraud");
    same.config.frequency = Frequency::phong;
    CHECK(study.error(same).maxLsb == 0);
    CHECK(study.error(knob(knobs, "gouraud")).maxLsb > 0);
}

TEST_CASE("reference.accuracy.pow_variants_within_their_known_bounds", "[unit]") {
    for (const double s : {10.0, 128.0}) {
        double stdRel = 0, expRel = 0, tableAbs = 0, schlickAbs = 0;
        const int steps = 20000;
        for (int k = 1; k <= steps; ++k) {
            const double x = double(k) / steps;
            const long double exact = std::pow(static_cast<long double>(x), static_cast<long double>(s));
            if (exact < 1e-30L) continue;  // exp2/log2 flushes below float's normal range
            auto rel = [&](double v) { return double(std::abs((v - exact) / exact)); };
            auto abs = [&](double v) { return double(std::abs(v - exact)); };
            stdRel = std::max(stdRel, rel(studyPow(PowMethod::stdPow, x, s)));
            expRel = std::max(expRel, rel(studyPow(PowMethod::exp2Log2, x, s)));
            tableAbs = std::max(tableAbs, abs(studyPow(PowMethod::table256, x, s)));
            schlickAbs = std::max(schlickAbs, abs(studyPow(PowMethod::schlick, x, s)));
        }
        CAPTURE(s, stdRel, expRel, tableAbs, schlickAbs);
        // std::pow in double: glibc's pow is correctly rounded but for rare cases, < 1 ulp.
        CHECK(stdRel <= std::ldexp(1.0, -52));
        // exp2/log2: log2's odd series stops at t⁷ with t = (m − 1)/(m + 1) ≤ 1/3, so it is short
        // by at most (2/ln 2)·t⁹/9/(1 − t²); s multiplies that in the exponent, which exp2 turns into
        // a relative error of ln 2 times it; exp2's degree-6 Taylor polynomial on |u| ≤ ln2/2 adds
        // u⁷/7!·e^u; float's roundings add a few 2^-24 times (1 + |y|).
        const double t = 1.0 / 3, logTail = 2 / std::log(2.0) * std::pow(t, 9) / 9 / (1 - t * t);
        const double u = std::log(2.0) / 2, expTail = std::pow(u, 7) / 5040 * std::exp(u);
        const double yMax = -std::log2(1e-30);
        const double expBound = std::log(2.0) * s * logTail + expTail + 8 * std::ldexp(1.0, -24) * (1 + yMax);
        CHECK(expRel <= expBound);
        CHECK(expRel >= 0.25 * std::log(2.0) * s * logTail);  // the truncation is really seen
        // table256: linear interpolation between k/255 has error ≤ h²/8·max f'' = s(s − 1)/(8·255²).
        const double tableBound = s * (s - 1) / (8 * 255.0 * 255.0);
        CHECK(tableAbs <= tableBound * (1 + 1e-9));
        CHECK(tableAbs >= 0.5 * tableBound);
        // Schlick's x/(s − s·x + x): with x = 1 − u/s it tends to 1/(1 + u) against x^s → e^-u, and
        // sup_u |e^-u − 1/(1 + u)| = 0.2036 bounds its absolute error for every s (approached from
        // below as s grows: 0.179 at s = 10, 0.2016 at s = 128).
        double sup = 0;
        for (int k = 1; k < 200000; ++k) sup = std::max(sup, std::abs(std::exp(-k / 1e4) - 1 / (1 + k / 1e4)));
        CHECK(sup == Approx(0.2036).margin(1e-4));
        CHECK(schlickAbs <= sup);
        CHECK(schlickAbs >= (s > 100 ? 0.19 : 0.15));
    }
}

TEST_CASE("reference.accuracy.fast_rsqrt_within_lomonts_bounds", "[unit]") {
    // Lomont (2003), "Fast inverse square root": 0x5f3759df has a relative error ≤ 0.0343768, and
    // after one Newton step ≤ 0.00175228.
    double plain = 0, newton = 0;
    for (int k = 0; k <= 100000; ++k) {
        const float x = float(std::pow(10.0, -3 + 6e-5 * k));
        const double exact = 1 / std::sqrt(double(x));
        plain = std::max(plain, std::abs(studyRsqrt(x, false) / exact - 1));
        newton = std::max(newton, std::abs(studyRsqrt(x, true) / exact - 1));
    }
    CAPTURE(plain, newton);
    CHECK(plain <= 0.0343769);
    CHECK(plain >= 0.034);
    CHECK(newton <= 0.0017523);
    CHECK(newton >= 0.0017);
}

TEST_CASE("reference.accuracy.isolated_approximations_ordered_and_bounded_in_the_image", "[unit]") {
    const std::vector<IsolatedKnob> knobs = isolatedKnobs();
    const KnobStudy study(studyScene({SurfaceKind::sphere, 1, 128, 32}));
    const ErrorStats exact = study.error(knob(knobs, "std::pow")), exp2 = study.error(knob(knobs, "pow exp2/log2")),
                     table = study.error(knob(knobs, "pow table256")), schlick = study.error(knob(knobs, "pow schlick")),
                     rsqrt = study.error(knob(knobs, "rsqrt")), newton = study.error(knob(knobs, "rsqrt+newton"));
    CAPTURE(exact.maxLsb, exp2.maxLsb, table.maxLsb, schlick.maxLsb, rsqrt.maxLsb, newton.maxLsb);
    // std::pow in long double is the long double row: exact to ~1e-17 LSB; every approximation
    // is far above it, and the specular term (s_cm·s_cl = 0.8 here, one light) scales each
    // approximation's bound on x^s into LSBs.
    CHECK(exact.maxLsb < 1e-12);
    CHECK(exp2.maxLsb > 1e6 * exact.maxLsb);
    CHECK(exp2.maxLsb <= 255 * 0.8 * (std::log(2.0) * 128 * 2 / std::log(2.0) * std::pow(1.0 / 3, 9) / 9 / (1 - 1.0 / 9) + 1e-4));
    CHECK(table.maxLsb <= 255 * 0.8 * 128 * 127 / (8 * 255.0 * 255.0) * (1 + 1e-6));
    CHECK(schlick.maxLsb <= 255 * 0.8 * 0.2037);
    CHECK(schlick.maxLsb > table.maxLsb);
    CHECK(table.maxLsb > exp2.maxLsb);
    CHECK(rsqrt.meanLsb > newton.meanLsb);
    CHECK(newton.meanLsb > 1e6 * exact.meanLsb);
}
