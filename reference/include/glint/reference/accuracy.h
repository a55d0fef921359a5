// The accuracy study renderer: the lit sphere or torus of a study scene drawn with each accuracy
// knob set independently, to be timed and compared with the ground truth (truth.h).
//
// The lighting is lighting.h's own sumOverLights(), the loop the conformance renderer runs; the
// knobs replace one ingredient each (the normalization and the pow, passed in as its Arithmetic;
// where the vectors come from) as parameters of the study, never as changes to the conformance
// renderer.
// The rasterizer here samples pixel centres with double edge functions and a plain depth test:
// the study measures shading, and GL's fill rule and snapping (raster.h) change no interior pixel.
//
// Not implemented: clipping (study geometry lies in front of the near plane), colour material,
// two-sided lighting, more than one object.
#pragma once

#include "glint/reference/scene.h"
#include "glint/reference/truth.h"

#include <string>
#include <vector>

namespace glint {

enum class Precision { float32, float64, float80 };  // float, double, long double
enum class Normalization {
    exact,            // v / ‖v‖ with the correctly rounded sqrt (lighting.h's safeNormalize)
    fastRsqrt,        // the bit-trick reciprocal square root (0x5f3759df), ~3.4% relative error
    fastRsqrtNewton,  // the same plus one Newton step, ~0.18%
    none,             // interpolated normals are not renormalized (other vectors stay exact)
};
enum class PowMethod {
    stdPow,    // std::pow
    exp2Log2,  // exp2(y·log2 x) from polynomials in float, the way llvmpipe's lp_bld_arit.c does
    table256,  // 256-entry table of x^s on [0,1] with linear interpolation (classic Mesa tnl)
    schlick,   // Schlick's rational x / (s − s·x + x)
};
enum class Frequency { flat, gouraud, phong };

struct AccuracyConfig {
    std::string name = "baseline";
    Precision precision = Precision::float32;
    Normalization normalization = Normalization::exact;
    PowMethod pow = PowMethod::stdPow;
    Frequency frequency = Frequency::phong;
    int segments = 64;                // u segments of the tessellation; v gets half
    bool perspectiveCorrect = true;   // attribute interpolation
    bool localViewer = true;          // false: the infinite viewer (0, 0, 1)
    bool interpolatedVectors = false; // Phong: VP_i and VP_e interpolated from the vertices
};

// The baseline, each knob varied alone from it, then a few combinations.
[[nodiscard]] std::vector<AccuracyConfig> studyConfigs();

// The study scenes: a sphere or a torus, with 1 or 8 positional lights, at shininess s.
struct StudySceneSpec {
    SurfaceKind surface = SurfaceKind::sphere;
    int lights = 1;
    double shininess = 10;
    int size = 512;
};
[[nodiscard]] std::vector<StudySceneSpec> studyScenes(int size);
[[nodiscard]] SceneDesc studyScene(const StudySceneSpec& spec);
[[nodiscard]] std::string studySceneName(const StudySceneSpec& spec);

// Renders `scene` (one sphere or torus object, no colour material) under `config`.
[[nodiscard]] LitImage renderStudy(const SceneDesc& scene, const AccuracyConfig& config);

// --- Each knob in isolation ------------------------------------------------------------------------
//
// Against the ray-cast truth every configuration carries the tessellation and coverage error of
// its mesh (a mean of 0.12 LSB at 64 segments), which hides float against long double (~1e-5
// LSB) and std::pow against exp2/log2. Here each knob's error is measured against a truth that
// differs from it in that knob only:
// - arithmetic knobs (precision, the normalization of the vectors, the pow) shade the ray-cast
//   per-pixel inputs (castSurface(): the exact hit point and normal) with that knob alone and
//   are compared with the extended truth, the same inputs lit in __float128. Precision rows
//   shade in their own precision; normalization and pow rows in long double, so that the knob's
//   approximation is the only error left;
// - tessellation rows render the mesh in long double (exact arithmetic) and are compared with
//   the ray-cast truth, also in long double;
// - shading frequency, interpolation, viewer, interpolated vectors and the normal left
//   unrenormalized render the mesh in long double at the baseline's 64 segments and are compared
//   with the baseline's geometry rendered in long double (Phong, perspective-correct, local
//   viewer, per-pixel vectors, renormalized): the same triangles, so the same coverage, and the
//   knob the only difference.
// Each row's time is that of its configuration in the baseline renderer (float, 64 segments,
// Phong, ...): the frame time of `config`, as the end-to-end table measures it.
enum class KnobTruth { extended, rayCast, mesh };

struct IsolatedKnob {
    std::string family;     // precision, pow, normalize, frequency, tessellation, interpolation, viewer
    std::string name;       // the row
    AccuracyConfig config;  // the baseline with this knob set: what is timed (its name: the timing's)
    KnobTruth truth = KnobTruth::extended;
    Precision shadedIn = Precision::float80;  // what the error is measured in (extended truth only)
};

[[nodiscard]] std::vector<IsolatedKnob> isolatedKnobs();

// One study scene's truths, computed once; error() measures one knob against the right one.
class KnobStudy {
public:
    explicit KnobStudy(const SceneDesc& scene);
    [[nodiscard]] ErrorStats error(const IsolatedKnob& knob) const;
    [[nodiscard]] const SurfaceSamples& samples() const { return samples_; }
    [[nodiscard]] const LitImage& rayCastTruth() const { return rayCast_; }
    [[nodiscard]] const ExtendedImage& extendedTruth() const { return extended_; }

private:
    SceneDesc scene_;
    SurfaceSamples samples_;
    LitImage rayCast_;
    ExtendedImage extended_;
    LitImage mesh_;  // the baseline's geometry in long double
};

// The ray-cast inputs shaded in `precision` with the normalization (of n, VP, VP_e and ĥ) and
// the pow of the arguments, everything else as lighting.h has it. With long double, exact and
// std::pow this is shadeTruth() to the bit. The normal is used as given when `normalization` is
// exact (it is unit to long double's rounding already), and renormalized by the approximation
// otherwise; `none` is exact here (there is no interpolation to leave unrenormalized).
[[nodiscard]] LongImage shadeSamples(const SurfaceSamples& samples, Precision precision, Normalization normalization,
                                     PowMethod pow);

// The approximations themselves, for tests of their known error bounds: x^s by `method` in
// double (exp2Log2 computes in float, as llvmpipe does; table256 builds its table for s), and
// 1/√x by the bit trick with or without its Newton step.
[[nodiscard]] double studyPow(PowMethod method, double x, double s);
[[nodiscard]] float studyRsqrt(float x, bool newton);

}  // namespace glint
