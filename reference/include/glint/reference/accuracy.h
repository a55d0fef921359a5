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

}  // namespace glint
