// The OSMesa backend: one OSMesa context per Backend, compatibility profile, RGBA with a 24-bit
// depth buffer, rendering straight into a client buffer (GL_FLOAT for float32 scenes,
// GL_UNSIGNED_BYTE for rgba8). OSMesa's rows are bottom-up (OSMESA_Y_UP defaults to true), the
// same order as Image, so the buffer is copied row for row.
//
// Choices the brief leaves open, and why:
// - The projection is loaded with glLoadMatrixd(ExpandedScene::projection) instead of
//   re-issuing glOrtho/glFrustum: both sides then start from the very same double matrix, and GL
//   rounds it to float exactly once, as it would the matrix glOrtho builds.
// - Lights are set under the identity modelview with the eye-space values of
//   ExpandedScene::lightsEye. glLightfv stores position and spot direction transformed by the
//   modelview in force (GL 2.1 §2.14.2), so this stores the same values as setting the scene's
//   values under the view, up to the float rounding of that one transform.
// - Phong has no fixed-function form: a GLSL 1.20 program reads the same glLight/glMaterial state
//   through gl_LightSource[i], gl_FrontMaterial/gl_BackMaterial and gl_LightModel and evaluates
//   the GL equation per fragment. Where GL leaves a choice open it takes Mesa's fixed-function
//   one (strict spot boundary with cos(cutoff) clamped to ≥ 0, shininess 0 gives specular 1
//   wherever n·VP > 0), so the mesa-* policies describe both shading paths. Colour material is
//   applied in the shader from the interpolated colour, because the gl_*Material uniforms hold
//   one value per draw and cannot follow a per-vertex glColor. GL_NORMALIZE (and RESCALE_NORMAL)
//   act on the per-vertex normal as in fixed function; the interpolated normal is always
//   renormalized per fragment, which is what Phong shading is (an interpolated normal is shorter
//   than 1 between vertices, and (n·ĥ)^s would punish that shortening s-fold).
#include "glint/suite/backend.h"

#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <fmt/format.h>
#include <glm/gtc/type_ptr.hpp>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <mutex>

namespace glint::suite {
namespace {

// Test hook (backend.h): GLINT_TEST_INJECT_GL_ERROR=<substring> makes every scene whose path
// contains the substring raise GL_INVALID_ENUM, so that a whole `glint check` run with one failing
// scene can be driven from the command line. Unset or empty: no effect.
bool injectionRequested(const std::string& scenePath) {
    const char* needle = std::getenv("GLINT_TEST_INJECT_GL_ERROR");
    return needle && *needle && scenePath.find(needle) != std::string::npos;
}

// Gallium creates its screen (and so picks the driver) once per process, at the first context.
std::mutex gDriverMutex;
std::string gProcessDriver;  // empty until the first context exists

const char* glErrorName(GLenum e) {
    switch (e) {
        case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
        case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
        case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
        case GL_STACK_OVERFLOW: return "GL_STACK_OVERFLOW";
        case GL_STACK_UNDERFLOW: return "GL_STACK_UNDERFLOW";
        case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
        case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
        default: return "unknown GL error";
    }
}

// Collects every pending error (GL may queue several) and throws if there was one.
void checkGl(std::string_view site) {
    std::string codes;
    for (int i = 0; i < 16; ++i) {
        const GLenum e = glGetError();
        if (e == GL_NO_ERROR) break;
        if (!codes.empty()) codes += ", ";
        codes += fmt::format("{} (0x{:04X})", glErrorName(e), unsigned(e));
    }
    if (!codes.empty()) throw BackendError(fmt::format("GL error {} after {}", codes, site));
}

GLenum glPrimitive(Primitive p) {
    switch (p) {
        case Primitive::points: return GL_POINTS;
        case Primitive::triangles: return GL_TRIANGLES;
        case Primitive::triangleStrip: return GL_TRIANGLE_STRIP;
        case Primitive::triangleFan: return GL_TRIANGLE_FAN;
        case Primitive::quads: return GL_QUADS;
        case Primitive::quadStrip: return GL_QUAD_STRIP;
        case Primitive::polygon: return GL_POLYGON;
    }
    return GL_TRIANGLES;
}

GLenum glFace(Face f) {
    switch (f) {
        case Face::front: return GL_FRONT;
        case Face::back: return GL_BACK;
        case Face::frontAndBack: return GL_FRONT_AND_BACK;
    }
    return GL_FRONT_AND_BACK;
}

GLenum glColorMaterialMode(ColorMaterialMode m) {
    switch (m) {
        case ColorMaterialMode::emission: return GL_EMISSION;
        case ColorMaterialMode::ambient: return GL_AMBIENT;
        case ColorMaterialMode::diffuse: return GL_DIFFUSE;
        case ColorMaterialMode::specular: return GL_SPECULAR;
        case ColorMaterialMode::ambientAndDiffuse: return GL_AMBIENT_AND_DIFFUSE;
    }
    return GL_AMBIENT_AND_DIFFUSE;
}

std::array<GLfloat, 4> f4(const glm::dvec4& v) {
    return {GLfloat(v.x), GLfloat(v.y), GLfloat(v.z), GLfloat(v.w)};
}

void setMaterial(GLenum face, const Material& m) {
    glMaterialfv(face, GL_AMBIENT, f4(m.ambient).data());
    glMaterialfv(face, GL_DIFFUSE, f4(m.diffuse).data());
    glMaterialfv(face, GL_SPECULAR, f4(m.specular).data());
    glMaterialfv(face, GL_EMISSION, f4(m.emission).data());
    glMaterialf(face, GL_SHININESS, GLfloat(m.shininess.value()));
}

void setLight(GLenum id, const Light& light) {
    glLightfv(id, GL_AMBIENT, f4(light.ambient).data());
    glLightfv(id, GL_DIFFUSE, f4(light.diffuse).data());
    glLightfv(id, GL_SPECULAR, f4(light.specular).data());
    glLightfv(id, GL_POSITION, f4(light.positionEye).data());
    const std::array<GLfloat, 3> dir{GLfloat(light.spotDirectionEye.x), GLfloat(light.spotDirectionEye.y),
                                     GLfloat(light.spotDirectionEye.z)};
    glLightfv(id, GL_SPOT_DIRECTION, dir.data());
    glLightf(id, GL_SPOT_EXPONENT, GLfloat(light.spotExponent.value()));
    glLightf(id, GL_SPOT_CUTOFF, GLfloat(light.spotCutoff.degrees()));
    glLightf(id, GL_CONSTANT_ATTENUATION, GLfloat(light.attenuation.constant()));
    glLightf(id, GL_LINEAR_ATTENUATION, GLfloat(light.attenuation.linear()));
    glLightf(id, GL_QUADRATIC_ATTENUATION, GLfloat(light.attenuation.quadratic()));
}

// --- Phong: the GL equation per fragment --------------------------------------------------------

constexpr const char* kPhongVertex = R"(#version 120
uniform bool uRescale;
uniform bool uNormalize;
varying vec3 vEye;
varying vec3 vNormal;
varying vec4 vColor;
void main() {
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
varying vec3 vEye;
varying vec3 vNormal;
varying vec4 vColor;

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
    vec4 color;
    if (uSeparateSpecular)
        color = clamp(vec4(sum, d.a), 0.0, 1.0) + clamp(vec4(specularSum, 0.0), 0.0, 1.0);
    else
        color = clamp(vec4(sum + specularSum, d.a), 0.0, 1.0);
    // Each colour clamped where fixed function clamps it per vertex; the sum left to GL, which
    // clamps it for a fixed-point framebuffer only, as for fixed function.
    gl_FragColor = color;
}
)";

struct ShaderEntryPoints {
    PFNGLCREATESHADERPROC createShader = nullptr;
    PFNGLSHADERSOURCEPROC shaderSource = nullptr;
    PFNGLCOMPILESHADERPROC compileShader = nullptr;
    PFNGLGETSHADERIVPROC getShaderiv = nullptr;
    PFNGLGETSHADERINFOLOGPROC getShaderInfoLog = nullptr;
    PFNGLDELETESHADERPROC deleteShader = nullptr;
    PFNGLCREATEPROGRAMPROC createProgram = nullptr;
    PFNGLATTACHSHADERPROC attachShader = nullptr;
    PFNGLLINKPROGRAMPROC linkProgram = nullptr;
    PFNGLGETPROGRAMIVPROC getProgramiv = nullptr;
    PFNGLGETPROGRAMINFOLOGPROC getProgramInfoLog = nullptr;
    PFNGLDELETEPROGRAMPROC deleteProgram = nullptr;
    PFNGLUSEPROGRAMPROC useProgram = nullptr;
    PFNGLGETUNIFORMLOCATIONPROC getUniformLocation = nullptr;
    PFNGLUNIFORM1IPROC uniform1i = nullptr;
};

template <class F> void load(F& fn, const char* name) {
    fn = reinterpret_cast<F>(OSMesaGetProcAddress(name));
    if (!fn) throw BackendUnavailable(fmt::format("OSMesa: no entry point {}", name));
}

ShaderEntryPoints loadShaderEntryPoints() {
    ShaderEntryPoints p;
    load(p.createShader, "glCreateShader");
    load(p.shaderSource, "glShaderSource");
    load(p.compileShader, "glCompileShader");
    load(p.getShaderiv, "glGetShaderiv");
    load(p.getShaderInfoLog, "glGetShaderInfoLog");
    load(p.deleteShader, "glDeleteShader");
    load(p.createProgram, "glCreateProgram");
    load(p.attachShader, "glAttachShader");
    load(p.linkProgram, "glLinkProgram");
    load(p.getProgramiv, "glGetProgramiv");
    load(p.getProgramInfoLog, "glGetProgramInfoLog");
    load(p.deleteProgram, "glDeleteProgram");
    load(p.useProgram, "glUseProgram");
    load(p.getUniformLocation, "glGetUniformLocation");
    load(p.uniform1i, "glUniform1i");
    return p;
}

class OsmesaBackend final : public Backend {
public:
    OsmesaBackend(std::string name, std::string driver, BackendOptions options)
        : name_(std::move(name)), options_(options) {
        {
            const std::lock_guard lock(gDriverMutex);
            if (gProcessDriver.empty()) {
                // Read by gallium when the process's first context creates its screen.
                setenv("GALLIUM_DRIVER", driver.c_str(), 1);
            } else if (gProcessDriver != driver) {
                throw BackendUnavailable(fmt::format(
                    "{}: this process already created an OSMesa context on {}; gallium picks one driver "
                    "per process (GALLIUM_DRIVER is read at the first context), so run {} in its own process",
                    name_, gProcessDriver, name_));
            }
            const std::array<int, 11> attribs{OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                                              OSMESA_PROFILE, OSMESA_COMPAT_PROFILE,
                                              OSMESA_CONTEXT_MAJOR_VERSION, 2, OSMESA_CONTEXT_MINOR_VERSION, 1, 0};
            ctx_ = OSMesaCreateContextAttribs(attribs.data(), nullptr);
            if (!ctx_)
                throw BackendUnavailable(fmt::format(
                    "{}: OSMesaCreateContextAttribs (RGBA, depth 24, compatibility profile, GL ≥ 2.1) failed", name_));
            gProcessDriver = driver;
        }
        // A context answers glGetString only once current; the 1×1 parking buffer serves.
        if (!OSMesaMakeCurrent(ctx_, parking_.data(), GL_FLOAT, 1, 1)) {
            OSMesaDestroyContext(ctx_);
            throw BackendUnavailable(fmt::format("{}: OSMesaMakeCurrent with a GL_FLOAT buffer failed", name_));
        }
        const auto str = [](GLenum e) {
            const auto* s = reinterpret_cast<const char*>(glGetString(e));
            return std::string(s ? s : "");
        };
        renderer_ = str(GL_RENDERER);
        version_ = str(GL_VERSION);
        glGetIntegerv(GL_SUBPIXEL_BITS, &subpixelBits_);
        if (renderer_.find(driver) == std::string::npos) {
            OSMesaDestroyContext(ctx_);
            throw BackendUnavailable(fmt::format("{}: GL_RENDERER is \"{}\", expected it to name {}", name_,
                                                 renderer_, driver));
        }
        try {
            gl_ = loadShaderEntryPoints();
            provokingVertex_ = reinterpret_cast<PFNGLPROVOKINGVERTEXPROC>(OSMesaGetProcAddress("glProvokingVertex"));
            checkGl("context creation");
        } catch (...) {
            OSMesaDestroyContext(ctx_);
            throw;
        }
    }

    ~OsmesaBackend() override {
        park();
        if (program_) gl_.deleteProgram(program_);
        OSMesaDestroyContext(ctx_);
    }
    OsmesaBackend(const OsmesaBackend&) = delete;
    OsmesaBackend& operator=(const OsmesaBackend&) = delete;

    [[nodiscard]] std::string name() const override { return name_; }

    void render(const SceneDesc& scene, const ExpandedScene& expanded, GlImage& out) override {
        if (scene.width <= 0 || scene.height <= 0)
            throw std::invalid_argument(fmt::format("scene size {}×{} is not positive", scene.width, scene.height));
        const auto w = std::size_t(scene.width), h = std::size_t(scene.height);
        const bool rgba8 = scene.framebuffer == FramebufferFormat::rgba8;
        // The colour buffer lives with the backend, as a window's would with its context, and the
        // context stays bound to it while scenes keep its size and format. A fresh buffer per
        // frame, or a rebinding (OSMesaMakeCurrent to another size makes llvmpipe allocate and
        // clear new renderbuffers, depth included), cost more in page faults than llvmpipe spent
        // drawing a 512² frame.
        if (!(bound_.valid && bound_.rgba8 == rgba8 && bound_.width == scene.width && bound_.height == scene.height)) {
            park();  // the context never points at storage about to move
            if (rgba8) byteBuffer_.assign(4 * w * h, 0);
            else floatBuffer_.assign(4 * w * h, 0.0f);
            void* buffer = rgba8 ? static_cast<void*>(byteBuffer_.data()) : static_cast<void*>(floatBuffer_.data());
            if (!OSMesaMakeCurrent(ctx_, buffer, rgba8 ? GL_UNSIGNED_BYTE : GL_FLOAT, scene.width, scene.height))
                throw BackendError(fmt::format("{}: OSMesaMakeCurrent {}×{} ({}) failed", name_, scene.width,
                                               scene.height, rgba8 ? "GL_UNSIGNED_BYTE" : "GL_FLOAT"));
            bound_ = {true, rgba8, scene.width, scene.height};
        }
        const std::vector<GLfloat>& floatBuffer = floatBuffer_;
        const std::vector<GLubyte>& byteBuffer = byteBuffer_;
        checkGl("OSMesaMakeCurrent");
        resetState();
        checkGl("state reset");

        setState(scene, expanded);
        if (options_.injectInvalidEnum || injectionRequested(scene.path))
            glEnable(0x7FFF);  // not an enum value: GL_INVALID_ENUM
        checkGl("state setup (viewport, clear, enables, projection, light model, lights, colour material)");

        for (std::size_t b = 0; b < expanded.batches.size(); ++b) {
            drawBatch(expanded.batches[b]);
            checkGl(fmt::format("batch {} (glMaterial, glLoadMatrixd, glBegin … glEnd)", b));
        }
        glFinish();
        checkGl("glFinish");

        out.renderer = renderer_;
        out.version = version_;
        out.subpixelBits = subpixelBits_;
        out.color.width = scene.width;
        out.color.height = scene.height;
        out.color.pixels.resize(w * h);
        // OSMesa's row 0 is the bottom row, as is Image's.
        for (std::size_t i = 0; i < w * h; ++i) {
            if (rgba8) {
                const GLubyte* p = &byteBuffer[4 * i];
                out.color.pixels[i] = glm::vec4(float(p[0]) / 255.0f, float(p[1]) / 255.0f, float(p[2]) / 255.0f,
                                                float(p[3]) / 255.0f);
            } else {
                const GLfloat* p = &floatBuffer[4 * i];
                out.color.pixels[i] = glm::vec4(p[0], p[1], p[2], p[3]);
            }
        }
    }

private:
    // The context is reused across scenes: undo what a previous scene may have enabled.
    void resetState() {
        if (program_) gl_.useProgram(0);
        for (int i = 0; i < kMaxLights; ++i) glDisable(GLenum(GL_LIGHT0 + i));
        for (GLenum cap : {GL_LIGHTING, GL_NORMALIZE, GL_RESCALE_NORMAL, GL_DEPTH_TEST, GL_CULL_FACE,
                           GL_COLOR_MATERIAL, GL_BLEND, GL_DITHER})
            glDisable(cap);
    }

    void setState(const SceneDesc& scene, const ExpandedScene& expanded) {
        glViewport(0, 0, scene.width, scene.height);
        glClearColor(GLfloat(scene.background.r), GLfloat(scene.background.g), GLfloat(scene.background.b),
                     GLfloat(scene.background.a));
        glClearDepth(1.0);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

        glShadeModel(scene.shadeModel == ShadeModel::flat ? GL_FLAT : GL_SMOOTH);
        if (scene.lighting) glEnable(GL_LIGHTING);
        if (scene.normalize) glEnable(GL_NORMALIZE);
        if (scene.rescaleNormal) glEnable(GL_RESCALE_NORMAL);
        if (scene.depthTest) {
            glEnable(GL_DEPTH_TEST);
            glDepthFunc(GL_LESS);
        }
        glFrontFace(scene.frontFace == FrontFace::ccw ? GL_CCW : GL_CW);
        if (scene.cullFace != CullFace::none) {
            glEnable(GL_CULL_FACE);
            glCullFace(scene.cullFace == CullFace::front  ? GL_FRONT
                       : scene.cullFace == CullFace::back ? GL_BACK
                                                          : GL_FRONT_AND_BACK);
        }
        if (provokingVertex_) {
            provokingVertex_(scene.provokingVertex == ProvokingVertex::first ? GL_FIRST_VERTEX_CONVENTION
                                                                             : GL_LAST_VERTEX_CONVENTION);
        } else if (scene.provokingVertex == ProvokingVertex::first) {
            throw BackendError(fmt::format("{}: the scene asks for the first-vertex convention and {} has no "
                                           "glProvokingVertex (GL 3.2 / ARB_provoking_vertex)", name_, renderer_));
        }

        glMatrixMode(GL_PROJECTION);
        glLoadMatrixd(glm::value_ptr(expanded.projection));
        glMatrixMode(GL_MODELVIEW);
        glLoadIdentity();

        glLightModelfv(GL_LIGHT_MODEL_AMBIENT, f4(scene.lightModel.ambient).data());
        glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, scene.lightModel.localViewer ? GL_TRUE : GL_FALSE);
        glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, scene.lightModel.twoSide ? GL_TRUE : GL_FALSE);
        glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, scene.lightModel.colorControl == ColorControl::separateSpecular
                                                        ? GL_SEPARATE_SPECULAR_COLOR
                                                        : GL_SINGLE_COLOR);
        if (expanded.lightsEye.size() > std::size_t(kMaxLights))
            throw std::invalid_argument(fmt::format("{} lights, GL has {}", expanded.lightsEye.size(), kMaxLights));
        // Under the identity modelview: lightsEye already holds what glLightfv stores.
        for (std::size_t i = 0; i < expanded.lightsEye.size(); ++i) {
            const auto id = GLenum(GL_LIGHT0 + GLenum(i));
            // A reused context may hold an earlier scene's light i: every parameter is set.
            setLight(id, expanded.lightsEye[i]);
            glEnable(id);
        }
        glColorMaterial(glFace(scene.colorMaterial.face), glColorMaterialMode(scene.colorMaterial.mode));
        if (scene.colorMaterial.enabled) glEnable(GL_COLOR_MATERIAL);
        glPointSize(1.0f);

        if (scene.shadeModel == ShadeModel::phong && scene.lighting) usePhong(scene, int(expanded.lightsEye.size()));
    }

    void usePhong(const SceneDesc& scene, int lights) {
        if (!program_) program_ = buildProgram();
        gl_.useProgram(program_);
        const auto set = [&](const char* uniform, int value) {
            const GLint loc = gl_.getUniformLocation(program_, uniform);
            if (loc >= 0) gl_.uniform1i(loc, value);  // -1: optimized out, nothing to set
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
        checkGl("Phong program uniforms");
    }

    GLuint compile(GLenum type, const char* source) {
        const GLuint s = gl_.createShader(type);
        gl_.shaderSource(s, 1, &source, nullptr);
        gl_.compileShader(s);
        GLint ok = GL_FALSE;
        gl_.getShaderiv(s, GL_COMPILE_STATUS, &ok);
        if (!ok) {
            std::array<char, 4096> log{};
            gl_.getShaderInfoLog(s, GLsizei(log.size()), nullptr, log.data());
            gl_.deleteShader(s);
            throw BackendError(fmt::format("{}: the Phong {} shader does not compile: {}", name_,
                                           type == GL_VERTEX_SHADER ? "vertex" : "fragment", log.data()));
        }
        return s;
    }

    GLuint buildProgram() {
        const GLuint vs = compile(GL_VERTEX_SHADER, kPhongVertex);
        const GLuint fs = compile(GL_FRAGMENT_SHADER, kPhongFragment);
        const GLuint p = gl_.createProgram();
        gl_.attachShader(p, vs);
        gl_.attachShader(p, fs);
        gl_.linkProgram(p);
        gl_.deleteShader(vs);  // flagged; freed with the program
        gl_.deleteShader(fs);
        GLint ok = GL_FALSE;
        gl_.getProgramiv(p, GL_LINK_STATUS, &ok);
        if (!ok) {
            std::array<char, 4096> log{};
            gl_.getProgramInfoLog(p, GLsizei(log.size()), nullptr, log.data());
            gl_.deleteProgram(p);
            throw BackendError(fmt::format("{}: the Phong program does not link: {}", name_, log.data()));
        }
        checkGl("Phong program build");
        return p;
    }

    static void drawBatch(const DrawBatch& batch) {
        // Always both faces: a face the scene does not distinguish still has the scene's material.
        setMaterial(GL_FRONT, batch.front);
        setMaterial(GL_BACK, batch.back);
        glMatrixMode(GL_MODELVIEW);
        glLoadMatrixd(glm::value_ptr(batch.modelview));
        const bool points = batch.draw == DrawMode::points || batch.primitive == Primitive::points;
        if (!batch.perVertexColor && !batch.vertices.empty()) {
            const Color& c = batch.vertices.front().color;
            glColor4d(c.r, c.g, c.b, c.a);
        }
        glBegin(points ? GL_POINTS : glPrimitive(batch.primitive));
        for (const Vertex& v : batch.vertices) {
            if (batch.perVertexColor) glColor4d(v.color.r, v.color.g, v.color.b, v.color.a);
            glNormal3d(v.normal.x, v.normal.y, v.normal.z);
            glVertex3d(v.position.x, v.position.y, v.position.z);
        }
        glEnd();
    }

    std::string name_;
    BackendOptions options_;
    OSMesaContext ctx_ = nullptr;
    std::string renderer_, version_;
    GLint subpixelBits_ = 0;
    ShaderEntryPoints gl_;
    PFNGLPROVOKINGVERTEXPROC provokingVertex_ = nullptr;
    GLuint program_ = 0;
    // Bound whenever no scene is being drawn, so the context never points at a freed buffer.
    std::array<GLfloat, 4> parking_{};
    std::vector<GLfloat> floatBuffer_;  // the colour buffer of the scene being drawn (float framebuffer)
    std::vector<GLubyte> byteBuffer_;   // … or of an rgba8 one
    struct Binding {
        bool valid = false;  // the context is current on floatBuffer_ or byteBuffer_ with these
        bool rgba8 = false;
        int width = 0, height = 0;
    } bound_;

    // Binds the context to the parking buffer (which lives as long as the backend).
    void park() {
        OSMesaMakeCurrent(ctx_, parking_.data(), GL_FLOAT, 1, 1);
        bound_.valid = false;
    }
};

}  // namespace

std::unique_ptr<Backend> makeBackend(std::string_view name, BackendOptions options) {
    if (name == "osmesa") return std::make_unique<OsmesaBackend>("osmesa", "llvmpipe", options);
    if (name == "osmesa-softpipe") return std::make_unique<OsmesaBackend>("osmesa-softpipe", "softpipe", options);
    throw std::invalid_argument(fmt::format("unknown backend \"{}\" (known: osmesa, osmesa-softpipe)", name));
}

std::vector<std::string> backendNames() { return {"osmesa", "osmesa-softpipe"}; }

}  // namespace glint::suite
