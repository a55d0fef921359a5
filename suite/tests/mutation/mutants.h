// The mutant catalogue of the mutation self-test (issue 14): one entry per injected driver bug,
// shared by the interposer (interposer.cpp, which applies the bug to the GL calls of a run) and the
// runner (runner.cpp, which runs `glint check` under each and prints the kill table). Plain C++
// with no glint types: the interposer is a preloaded library that links nothing of glint.
//
// A mutant is chosen with GLINT_MUTANT=<name>; a ladder rung with GLINT_MUTANT=ladder:<param>:<±k>,
// the parameter scaled by 1 ± 2⁻ᵏ (or, for normal_angle, the normal rotated by ±2⁻ᵏ rad).
//
// Magnitude: `lsb` for a mutant that changes some pixel of the catalogue by one 8-bit level or
// more in real arithmetic (so the rgba8 comparison must catch it), `subLsb` for one that may stay
// below a level everywhere (only the float comparison is asked to catch it). Where a mutant's
// size depends on the scene, it is `lsb` only if the reasoning in its description shows a level.
//
// Equivalent mutants carry the proof that they cannot change an image on this stack (Mesa
// llvmpipe/softpipe through OSMesa); the runner checks the claim too: their images must be
// bit-identical to the unmutated run on every scene.
#pragma once

#include <cstddef>

namespace glint::mutation {

enum class MutantClass { state, geometry, shader, framebuffer };
enum class Magnitude { lsb, subLsb };

// X(id, name, class, magnitude, description)
#define GLINT_MUTANTS(X)                                                                                           \
    /* state: a term, an enable or a parameter ignored, or taken from the wrong face or light */                   \
    X(lightAmbientDropped, "state.light_ambient_dropped", state, lsb, "every light's GL_AMBIENT sent as (0,0,0,1)") \
    X(light1DiffuseToLight0, "state.light1_diffuse_to_light0", state, lsb,                                         \
      "GL_LIGHT1's GL_DIFFUSE also stored as GL_LIGHT0's (set after it, so it overwrites it)")                     \
    X(lightSpecularDropped, "state.light_specular_dropped", state, lsb, "every light's GL_SPECULAR sent as 0")     \
    X(lightSpecularFromDiffuse, "state.light_specular_from_diffuse", state, lsb,                                   \
      "a light's GL_SPECULAR replaced by its GL_DIFFUSE")                                                          \
    X(positionalAsDirectional, "state.positional_light_as_directional", state, lsb,                                \
      "GL_POSITION's w forced to 0: a positional light becomes directional along its position")                   \
    X(attenuationK0Ignored, "state.attenuation_k0_ignored", state, lsb, "GL_CONSTANT_ATTENUATION sent as 1")       \
    X(attenuationK1Dropped, "state.attenuation_k1_dropped", state, lsb, "GL_LINEAR_ATTENUATION sent as 0")         \
    X(attenuationK2Dropped, "state.attenuation_k2_dropped", state, lsb, "GL_QUADRATIC_ATTENUATION sent as 0")      \
    X(spotExponentIgnored, "state.spot_exponent_ignored", state, lsb, "GL_SPOT_EXPONENT sent as 0")                \
    X(spotCutoffIgnored, "state.spot_cutoff_ignored", state, lsb, "GL_SPOT_CUTOFF sent as 180 (no spot)")          \
    X(spotDirectionIgnored, "state.spot_direction_ignored", state, lsb,                                            \
      "GL_SPOT_DIRECTION sent as the default (0,0,-1)")                                                            \
    X(localViewerIgnored, "state.local_viewer_ignored", state, lsb,                                                \
      "GL_LIGHT_MODEL_LOCAL_VIEWER (and the Phong program's uLocalViewer) forced false")                           \
    X(localViewerForced, "state.local_viewer_forced", state, lsb, "GL_LIGHT_MODEL_LOCAL_VIEWER forced true")       \
    X(twoSideIgnored, "state.two_side_ignored", state, lsb, "GL_LIGHT_MODEL_TWO_SIDE (and uTwoSide) forced false") \
    X(separateSpecularIgnored, "state.separate_specular_ignored", state, lsb,                                      \
      "GL_LIGHT_MODEL_COLOR_CONTROL forced to GL_SINGLE_COLOR (and uSeparateSpecular false)")                      \
    X(globalAmbientDropped, "state.global_ambient_dropped", state, lsb, "GL_LIGHT_MODEL_AMBIENT sent as 0")        \
    X(backMaterialFromFront, "state.back_material_from_front", state, lsb,                                         \
      "glMaterial(GL_BACK, p) sends the front face's last value of p: the back material ignored")                  \
    X(frontMaterialFromBack, "state.front_material_from_back", state, lsb,                                         \
      "glMaterial(GL_BACK, …) stored on both faces: the front material lost")                                      \
    X(materialEmissionDropped, "state.material_emission_dropped", state, lsb, "GL_EMISSION sent as 0")             \
    X(materialAmbientDropped, "state.material_ambient_dropped", state, lsb, "the material's GL_AMBIENT sent as 0") \
    X(materialSpecularDropped, "state.material_specular_dropped", state, lsb,                                      \
      "the material's GL_SPECULAR sent as 0")                                                                      \
    X(diffuseAlphaIgnored, "state.diffuse_alpha_ignored", state, lsb,                                              \
      "the material's GL_DIFFUSE alpha (the lit colour's alpha) sent as 1")                                        \
    X(shininessIgnored, "state.shininess_ignored", state, lsb, "GL_SHININESS sent as 0")                           \
    X(colorMaterialFaceSwapped, "state.color_material_face_swapped", state, lsb,                                   \
      "glColorMaterial's face: FRONT and BACK swapped, FRONT_AND_BACK as FRONT (and the program's uniforms)")      \
    X(colorMaterialModeWrong, "state.color_material_mode_wrong", state, lsb,                                       \
      "glColorMaterial's mode: AMBIENT_AND_DIFFUSE as DIFFUSE, DIFFUSE as AMBIENT_AND_DIFFUSE, AMBIENT as "        \
      "DIFFUSE, EMISSION as AMBIENT, SPECULAR as DIFFUSE (and uColorMaterialMode)")                                \
    X(colorMaterialIgnored, "state.color_material_ignored", state, lsb,                                            \
      "glEnable(GL_COLOR_MATERIAL) ignored (and the program's colour-material uniforms false)")                    \
    X(normalizeIgnored, "state.normalize_ignored", state, lsb, "glEnable(GL_NORMALIZE) ignored (and uNormalize)")  \
    X(rescaleNormalIgnored, "state.rescale_normal_ignored", state, lsb,                                            \
      "glEnable(GL_RESCALE_NORMAL) ignored (and uRescale)")                                                        \
    X(light1Disabled, "state.light1_disabled", state, lsb,                                                         \
      "glEnable(GL_LIGHT1) ignored (the Phong program: uNumLights at most 1)")                                     \
    X(lightingIgnored, "state.lighting_ignored", state, lsb, "glEnable(GL_LIGHTING) ignored (fixed function)")     \
    X(flatAsSmooth, "state.flat_as_smooth", state, lsb, "glShadeModel(GL_FLAT) sent as GL_SMOOTH")                 \
    X(smoothAsFlat, "state.smooth_as_flat", state, lsb, "glShadeModel(GL_SMOOTH) sent as GL_FLAT")                 \
    X(cullFaceIgnored, "state.cull_face_ignored", state, lsb, "glEnable(GL_CULL_FACE) ignored")                    \
    X(depthTestIgnored, "state.depth_test_ignored", state, lsb, "glEnable(GL_DEPTH_TEST) ignored")                 \
    X(frontFaceInverted, "state.front_face_inverted", state, lsb, "glFrontFace: GL_CCW and GL_CW swapped")         \
    X(perVertexColorHeld, "state.per_vertex_color_held", state, lsb,                                               \
      "glColor inside glBegin/glEnd ignored after the first vertex's")                                             \
    X(ditherKept, "state.dither_kept", state, lsb, "glDisable(GL_DITHER) ignored: dithering left on")              \
    /* geometry */                                                                                                 \
    X(normalRotated1Deg, "geometry.normal_rotated_1deg", geometry, lsb,                                            \
      "every glNormal rotated by 1 degree about the oblique axis (1,2,3)/|…|")                                     \
    X(normalRotatedTenthDeg, "geometry.normal_rotated_0.1deg", geometry, lsb,                                      \
      "every glNormal rotated by 0.1 degree (1.7e-3 rad: ≥ 1 level where n·L ≈ 0.5 and the term is ≥ 0.6)")        \
    X(normalMatrixM, "geometry.normal_matrix_m", geometry, lsb,                                                    \
      "normals transformed by the modelview M instead of M^-T (glNormal n sent as MᵀM n)")                         \
    X(normalUntransformed, "geometry.normal_untransformed", geometry, lsb,                                         \
      "normals not transformed at all (glNormal n sent as Mᵀ n)")                                                  \
    X(normalNegated, "geometry.normal_negated", geometry, lsb, "every glNormal negated")                           \
    X(normalQuantized, "geometry.normal_quantized_8bit", geometry, subLsb,                                         \
      "normals stored as signed bytes (each component rounded to 1/127)")                                          \
    X(firstVertexNudged, "geometry.first_vertex_nudged", geometry, lsb,                                            \
      "the first vertex of each glBegin moved by +0.02 in object x")                                               \
    X(provokingVertexSwapped, "geometry.provoking_vertex_swapped", geometry, lsb,                                  \
      "glProvokingVertex: first and last vertex conventions swapped")                                              \
    X(provokingVertexIgnored, "geometry.provoking_vertex_ignored", geometry, lsb,                                  \
      "glProvokingVertex ignored: always the last vertex (GL's default)")                                          \
    X(viewportShifted, "geometry.viewport_shifted_1px", geometry, lsb, "glViewport's x moved by one pixel")        \
    X(spotDirectionRotated, "geometry.spot_direction_rotated_1deg", geometry, lsb,                                 \
      "GL_SPOT_DIRECTION rotated by 1 degree about (1,2,3)/|…|")                                                   \
    X(lightPositionMoved, "geometry.light_position_moved", geometry, lsb,                                          \
      "a positional light's eye-space position moved by (0.05, 0, 0)")                                             \
    /* shader: the Phong program's source as passed to glShaderSource */                                           \
    X(noRenormalize, "shader.no_renormalize", shader, lsb, "the interpolated normal is not renormalized")          \
    X(halfwayUnnormalized, "shader.halfway_unnormalized", shader, lsb, "the halfway vector VP + VPe not normalized") \
    X(phongReflection, "shader.reflection_instead_of_halfway", shader, lsb,                                        \
      "specular from reflect(-VP, n)·VPe (Phong) instead of n·ĥ (Blinn, as GL)")                                   \
    X(gateRemoved, "shader.gate_removed", shader, lsb, "specular not gated on n·VP > 0")                           \
    X(diffuseUnclamped, "shader.diffuse_unclamped", shader, lsb, "diffuse uses n·VP, not max(n·VP, 0)")            \
    X(powExponentOff, "shader.pow_exponent_plus_1", shader, lsb, "specular exponent shininess + 1")                \
    X(spotPowDropped, "shader.spot_pow_dropped", shader, lsb, "spot factor 1 inside the cone (exponent ignored)")  \
    X(spotCosUnclamped, "shader.spot_cos_unclamped", shader, lsb, "max(cos angle, 0) of the spot test dropped")    \
    X(backNormalNotFlipped, "shader.back_normal_not_flipped", shader, lsb,                                         \
      "two-sided lighting of a back face uses n, not -n")                                                          \
    X(ambientUnattenuated, "shader.light_ambient_unattenuated", shader, lsb,                                       \
      "a light's ambient term not scaled by attenuation and spot")                                                 \
    X(distanceNotSquared, "shader.distance_not_squared", shader, lsb, "quadratic attenuation k2·d instead of k2·d²") \
    X(vertexAlwaysNormalize, "shader.vertex_always_normalizes", shader, lsb,                                       \
      "the vertex shader normalizes the eye normal without GL_NORMALIZE")                                          \
    X(infiniteViewerAlways, "shader.infinite_viewer_always", shader, lsb, "VPe is (0,0,1) even for a local viewer") \
    /* framebuffer: the colour buffer after glFinish (OSMesa) or what glReadPixels returns (EGL) */                \
    X(fp16Storage, "framebuffer.fp16_storage", framebuffer, subLsb,                                                \
      "the float result stored as binary16 (float framebuffer; rgba8 unchanged)")                                  \
    X(bias1e5, "framebuffer.bias_1e-5", framebuffer, subLsb,                                                       \
      "+1e-5 on r, g, b of every drawn pixel (float framebuffer; rgba8 unchanged)")                                \
    X(halfLsbRed, "framebuffer.red_plus_half_lsb", framebuffer, subLsb,                                            \
      "+0.5/255 on the red of every drawn pixel (float framebuffer; rgba8 unchanged)")                             \
    X(redPlus1Lsb, "framebuffer.red_plus_1lsb", framebuffer, lsb, "+1 level (1/255) on the red of every drawn pixel") \
    X(greenMinus1Lsb, "framebuffer.green_minus_1lsb", framebuffer, lsb,                                            \
      "-1 level (1/255) on the green of every drawn pixel")                                                        \
    X(alphaMinus1Lsb, "framebuffer.alpha_minus_1lsb", framebuffer, lsb,                                            \
      "-1 level (1/255) on the alpha of every drawn pixel")                                                        \
    X(onePixelWrong, "framebuffer.one_pixel_wrong", framebuffer, lsb,                                              \
      "+8 levels on the red of one drawn pixel (the one nearest the image centre)")

enum class MutantId {
#define GLINT_MUTANT_ID(id, name, cls, mag, desc) id,
    GLINT_MUTANTS(GLINT_MUTANT_ID)
#undef GLINT_MUTANT_ID
};

struct MutantInfo {
    MutantId id;
    const char* name;
    MutantClass cls;
    Magnitude magnitude;
    const char* description;
};

inline constexpr MutantInfo kMutants[] = {
#define GLINT_MUTANT_INFO(id, name, cls, mag, desc) \
    {MutantId::id, name, MutantClass::cls, Magnitude::mag, desc},
    GLINT_MUTANTS(GLINT_MUTANT_INFO)
#undef GLINT_MUTANT_INFO
};
inline constexpr std::size_t kMutantCount = sizeof kMutants / sizeof kMutants[0];

// The proof that a mutant cannot change an image on this stack, or nullptr. (The runner also
// requires its images to equal the unmutated ones bit for bit on every scene.)
inline const char* equivalenceProof(MutantId id) {
    switch (id) {
        case MutantId::ditherKept:
            // GL_DITHER reaches a Gallium driver only as pipe_blend_state::dither (the state
            // tracker's blend atom). llvmpipe's blend code generator (lp_bld_blend*.c,
            // lp_state_fs.c) never reads that bit, and softpipe's blend stage (sp_quad_blend.c)
            // has no dithering; softpipe reads it only to choose its unblended fast path, which
            // writes the same clamped colour. Both drivers round float to 8 bits the same way
            // with the bit set or not, and a float buffer is never dithered (GL 2.1 §4.1.9).
            return "llvmpipe and softpipe implement no dithering: pipe_blend_state::dither is read by neither "
                   "driver's blend code";
        case MutantId::spotCosUnclamped:
            // The program computes spot = cosCutoff < cosAngle ? … : 0 with cosCutoff =
            // max(spotCosCutoff, 0) ≥ 0 and cosAngle = max(d, 0). The mutant uses cosAngle = d.
            // If d > 0 both give the same cosAngle. If d ≤ 0 the original has cosAngle = 0 and
            // cosCutoff < 0 is false; the mutant has d ≤ 0 ≤ cosCutoff, so cosCutoff < d is false:
            // both give spot = 0. A NaN d makes both comparisons false (or max returns 0): 0 again.
            return "cosCutoff is clamped to >= 0, so the comparison cosCutoff < cos is false for every cos <= 0 "
                   "with or without the clamp of cos";
        default: return nullptr;
    }
}

// The sensitivity ladders: a parameter scaled by 1 ± 2⁻ᵏ, k = 1 … kLadderMaxK.
#define GLINT_LADDERS(X)                                                                               \
    X(lightDiffuse, "light_diffuse", "every light's GL_DIFFUSE rgb × (1 ± 2^-k)")                       \
    X(lightSpecular, "light_specular", "every light's GL_SPECULAR rgb × (1 ± 2^-k)")                    \
    X(shininess, "shininess", "GL_SHININESS × (1 ± 2^-k)")                                              \
    X(attenuationLinear, "attenuation_linear", "GL_LINEAR_ATTENUATION × (1 ± 2^-k)")                    \
    X(spotExponent, "spot_exponent", "GL_SPOT_EXPONENT × (1 ± 2^-k)")                                   \
    X(lightPosition, "light_position", "a positional light's eye-space xyz × (1 ± 2^-k)")               \
    X(normalAngle, "normal_angle", "every glNormal rotated by ±2^-k rad about (1,2,3)/|…|")

enum class LadderId {
#define GLINT_LADDER_ID(id, name, desc) id,
    GLINT_LADDERS(GLINT_LADDER_ID)
#undef GLINT_LADDER_ID
};
struct LadderInfo {
    LadderId id;
    const char* name;
    const char* description;
};
inline constexpr LadderInfo kLadders[] = {
#define GLINT_LADDER_INFO(id, name, desc) {LadderId::id, name, desc},
    GLINT_LADDERS(GLINT_LADDER_INFO)
#undef GLINT_LADDER_INFO
};
inline constexpr int kLadderMaxK = 24;

// The interposer's exit status when a mutant cannot be applied (a shader pattern no longer in
// the program's source): the runner reports the mutant as broken, never as killed.
inline constexpr int kMutantNotApplicable = 97;

}  // namespace glint::mutation
