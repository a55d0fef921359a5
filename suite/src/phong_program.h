// Phong shading has no fixed-function form: a GLSL 1.20 program that evaluates GL's lighting
// equation (GL 2.1 §2.14.1) per fragment from the fixed-function state itself (gl_LightSource,
// gl_FrontMaterial / gl_BackMaterial, gl_LightModel), so that a Phong scene sets its lights and
// materials with the same glLight / glMaterial calls as a Gouraud one.
#pragma once

#include "glint/reference/scene.h"
#include "glint/suite/gl_context.h"

#include <string_view>

namespace glint::suite {

// Compiles and links the program on the current context; BackendError with the info log if the
// driver refuses it.
[[nodiscard]] GLuint buildPhongProgram(const GlApi& gl, std::string_view backendName);

// Makes `program` current and sets the uniforms that carry the state gl_* variables do not hold
// (enables, light-model flags, colour material): `lights` lights are on, GL_LIGHT0 upwards.
void usePhongProgram(const GlApi& gl, GLuint program, const SceneDesc& scene, int lights);

// The current program's texture uniforms for the next batch: its texture's environment, or
// texturing off (null).
void setPhongTexture(const GlApi& gl, GLuint program, const TextureDesc* texture);

}  // namespace glint::suite
