// The Phong program (phong_program.h). Where GL leaves a choice open it takes Mesa's
// fixed-function one (strict spot boundary with cos(cutoff) clamped to ≥ 0, shininess 0 gives
// specular 1 wherever n·VP > 0), so the mesa-* policies describe both shading paths. Colour
// material is applied in the shader from the interpolated colour, because the gl_*Material
// uniforms hold one value per draw and cannot follow a per-vertex glColor. GL_NORMALIZE (and
// RESCALE_NORMAL) act on the per-vertex normal as in fixed function; the interpolated normal is
// always renormalized per fragment, which is what Phong shading is (an interpolated normal is
// shorter than 1 between vertices, and (n·ĥ)^s would punish that shortening s-fold). A textured
// batch applies its texture as fixed function does (GL 2.1 §3.8.13, §3.9): texture2D at the
// interpolated coordinate, GL_MODULATE or GL_REPLACE on the primary colour (which holds the
// specular term too under GL_SINGLE_COLOR), then the separate specular colour added.
#include "phong_program.h"

#include "gl_common.h"

#include <array>

namespace glint::suite {
namespace {

constexpr const char* kPhongVertex = R"(#version 120
uniform bool uRescale;
uniform bool uNormalize;
varying vec3 vEye;
varying vec3 vNormal;
varying vec4 vColor;
varying vec2 vTexCoord;
void main() {
    vTexCoord = gl_MultiTexCoord0.xy;  // the texture matrix is the identity
    vec4 eye = gl_ModelViewMatrix * gl_Vertex;
    vEye = eye.xyz / eye.w;
    vec3 n = gl_NormalMatrix * gl_Normal;
    if (uRescale) n *= gl_NormalScale;
    if (uNormalize && dot(n, n) > 0.0) n = normalize(n);
    vNormal = n;
    vColor = gl_Color;
    gl_Position = ftransform();  // the fixed-function transform: same coverage as Gouraud
}
)";

// Colour material modes as integers, in the order of glint::ColorMaterialMode.
constexpr const char* kPhongFragment = R"(#version 120
uniform int uNumLights;
uniform bool uLocalViewer;
uniform bool uTwoSide;
uniform bool uSeparateSpecular;
uniform bool uColorMaterialFront;
uniform bool uColorMaterialBack;
uniform int uColorMaterialMode;  // 0 emission, 1 ambient, 2 diffuse, 3 specular, 4 ambient+diffuse
uniform bool uTexture;
uniform bool uTextureReplace;    // GL_REPLACE; else GL_MODULATE
uniform sampler2D uSampler;      // texture unit 0
varying vec3 vEye;
varying vec3 vNormal;
varying vec4 vColor;
varying vec2 vTexCoord;

vec3 safeNormalize(vec3 v) {
    float len = length(v);
    return len > 0.0 ? v / len : vec3(0.0);
}
// a^b with b = 0 giving 1 (Mesa's shininess-0 fast path; GLSL leaves pow(0, 0) undefined).
float lightingPow(float a, float b) {
    if (b == 0.0) return 1.0;
    if (a <= 0.0) return 0.0;
    return pow(a, b);
}

void main() {
    bool back = uTwoSide && !gl_FrontFacing;
    vec3 n = safeNormalize(back ? -vNormal : vNormal);
    vec4 e = back ? gl_BackMaterial.emission : gl_FrontMaterial.emission;
    vec4 a = back ? gl_BackMaterial.ambient : gl_FrontMaterial.ambient;
    vec4 d = back ? gl_BackMaterial.diffuse : gl_FrontMaterial.diffuse;
    vec4 s = back ? gl_BackMaterial.specular : gl_FrontMaterial.specular;
    float shininess = back ? gl_BackMaterial.shininess : gl_FrontMaterial.shininess;
    if (back ? uColorMaterialBack : uColorMaterialFront) {
        if (uColorMaterialMode == 0) e = vColor;
        if (uColorMaterialMode == 1 || uColorMaterialMode == 4) a = vColor;
        if (uColorMaterialMode == 2 || uColorMaterialMode == 4) d = vColor;
        if (uColorMaterialMode == 3) s = vColor;
    }
    vec3 vpe = uLocalViewer ? safeNormalize(-vEye) : vec3(0.0, 0.0, 1.0);
    vec3 sum = e.rgb + a.rgb * gl_LightModel.ambient.rgb;
    vec3 specularSum = vec3(0.0);
    for (int i = 0; i < 8; ++i) {
        if (i >= uNumLights) break;
        vec4 p = gl_LightSource[i].position;
        vec3 vp;
        float att = 1.0;
        if (p.w != 0.0) {
            vec3 toLight = p.xyz / p.w - vEye;
            float dist = length(toLight);
            vp = safeNormalize(toLight);
            float denom = gl_LightSource[i].constantAttenuation + gl_LightSource[i].linearAttenuation * dist +
                          gl_LightSource[i].quadraticAttenuation * dist * dist;
            att = denom > 0.0 ? 1.0 / denom : 3.4028235e38;
        } else {
            vp = safeNormalize(p.xyz);
        }
        float spot = 1.0;
        if (gl_LightSource[i].spotCutoff != 180.0) {
            float cosAngle = max(dot(-vp, safeNormalize(gl_LightSource[i].spotDirection)), 0.0);
            float cosCutoff = max(gl_LightSource[i].spotCosCutoff, 0.0);
            spot = cosCutoff < cosAngle ? lightingPow(cosAngle, gl_LightSource[i].spotExponent) : 0.0;
        }
        float scale = att * spot;
        if (scale == 0.0) continue;
        float nDotVp = dot(n, vp);
        vec3 lit = a.rgb * gl_LightSource[i].ambient.rgb + max(nDotVp, 0.0) * d.rgb * gl_LightSource[i].diffuse.rgb;
        sum += scale * lit;
        if (nDotVp > 0.0) {
            float nDotH = max(dot(n, safeNormalize(vp + vpe)), 0.0);
            specularSum += scale * lightingPow(nDotH, shininess) * s.rgb * gl_LightSource[i].specular.rgb;
        }
    }
    vec4 primary = clamp(vec4(uSeparateSpecular ? sum : sum + specularSum, d.a), 0.0, 1.0);
    vec4 secondary = uSeparateSpecular ? clamp(vec4(specularSum, 0.0), 0.0, 1.0) : vec4(0.0);
    if (uTexture) {
        vec4 texel = texture2D(uSampler, vTexCoord);
        primary = uTextureReplace ? texel : primary * texel;
    }
    vec4 color = primary + secondary;
    // Each colour clamped where fixed function clamps it per vertex; the sum left to GL, which
    // clamps it for a fixed-point framebuffer only, as for fixed function.
    gl_FragColor = color;
}
)";

GLuint compile(const GlApi& gl, GLenum type, const char* source, std::string_view backendName) {
    const GLuint s = gl.CreateShader(type);
    gl.ShaderSource(s, 1, &source, nullptr);
    gl.CompileShader(s);
    GLint ok = GL_FALSE;
    gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        std::array<char, 4096> log{};
        gl.GetShaderInfoLog(s, GLsizei(log.size()), nullptr, log.data());
        gl.DeleteShader(s);
        throw BackendError(fmt::format("{}: the Phong {} shader does not compile: {}", backendName,
                                       type == GL_VERTEX_SHADER ? "vertex" : "fragment", log.data()));
    }
    return s;
}

}  // namespace

GLuint buildPhongProgram(const GlApi& gl, std::string_view backendName) {
    const GLuint vs = compile(gl, GL_VERTEX_SHADER, kPhongVertex, backendName);
    const GLuint fs = compile(gl, GL_FRAGMENT_SHADER, kPhongFragment, backendName);
    const GLuint p = gl.CreateProgram();
    gl.AttachShader(p, vs);
    gl.AttachShader(p, fs);
    gl.LinkProgram(p);
    gl.DeleteShader(vs);  // flagged; freed with the program
    gl.DeleteShader(fs);
    GLint ok = GL_FALSE;
    gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        std::array<char, 4096> log{};
        gl.GetProgramInfoLog(p, GLsizei(log.size()), nullptr, log.data());
        gl.DeleteProgram(p);
        throw BackendError(fmt::format("{}: the Phong program does not link: {}", backendName, log.data()));
    }
    checkGl(gl, "Phong program build");
    return p;
}

void usePhongProgram(const GlApi& gl, GLuint program, const SceneDesc& scene, int lights) {
    gl.UseProgram(program);
    const auto set = [&](const char* uniform, int value) {
        const GLint loc = gl.GetUniformLocation(program, uniform);
        if (loc >= 0) gl.Uniform1i(loc, value);  // -1: optimized out, nothing to set
    };
    const ColorMaterial& cm = scene.colorMaterial;
    set("uNumLights", lights);
    set("uRescale", scene.rescaleNormal ? 1 : 0);
    set("uNormalize", scene.normalize ? 1 : 0);
    set("uLocalViewer", scene.lightModel.localViewer ? 1 : 0);
    set("uTwoSide", scene.lightModel.twoSide ? 1 : 0);
    set("uSeparateSpecular", scene.lightModel.colorControl == ColorControl::separateSpecular ? 1 : 0);
    set("uColorMaterialFront", cm.enabled && cm.face != Face::back ? 1 : 0);
    set("uColorMaterialBack", cm.enabled && cm.face != Face::front ? 1 : 0);
    set("uColorMaterialMode", int(cm.mode));
    set("uSampler", 0);
    set("uTexture", 0);
    checkGl(gl, "Phong program uniforms");
}

void setPhongTexture(const GlApi& gl, GLuint program, const TextureDesc* texture) {
    const auto set = [&](const char* uniform, int value) {
        const GLint loc = gl.GetUniformLocation(program, uniform);
        if (loc >= 0) gl.Uniform1i(loc, value);
    };
    set("uTexture", texture ? 1 : 0);
    set("uTextureReplace", texture && texture->env == TextureEnv::replace ? 1 : 0);
}

}  // namespace glint::suite
