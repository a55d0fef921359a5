// libglint_mutate.so: an LD_PRELOAD library that injects one driver bug (mutants.h) into the GL
// calls of a glint run. glint reaches GL only through OSMesaGetProcAddress / eglGetProcAddress
// (gl_context.h: the GlApi table) and binds OSMesa's colour buffer with OSMesaMakeCurrent, so
// those three are the entry points wrapped here: a GetProcAddress of a function below hands back
// a wrapper that changes the call's arguments (or its result) and forwards it to the driver's own
// function (the real GetProcAddress, found with dlsym(RTLD_NEXT)).
//
// GLINT_MUTANT=<name> or ladder:<param>:<±k> chooses the mutant. Unset or empty, every wrapper
// forwards its arguments untouched (the runner checks that images are then bit-identical to a
// run without this library). An unknown name, or a shader pattern missing from the source the
// program passes, ends the process with kMutantNotApplicable: a mutant that did not apply must
// never count as killed.
//
// Not implemented: vertex arrays and glDrawArrays/glDrawElements (glint draws in immediate
// mode), any GL call made other than through GetProcAddress, several contexts of one process
// with different buffers (glint binds one at a time; the last OSMesaMakeCurrent is the one used).
#include "mutants.h"

#include <EGL/egl.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <string_view>
#include <utility>

namespace {

using namespace glint::mutation;

[[noreturn]] void notApplicable(const std::string& why) {
    std::fprintf(stderr, "glint-mutation: %s\n", why.c_str());
    std::fflush(stderr);
    _exit(kMutantNotApplicable);
}

// The chosen mutant, parsed once from GLINT_MUTANT.
struct Config {
    bool mutant = false;  // a catalogue mutant
    MutantId id{};
    bool ladder = false;  // a ladder rung
    LadderId ladderId{};
    double factor = 1;  // 1 ± 2^-k
    double angle = 0;   // ±2^-k rad, for normal_angle

    [[nodiscard]] bool is(MutantId m) const { return mutant && id == m; }
    [[nodiscard]] bool isLadder(LadderId l) const { return ladder && ladderId == l; }
};

Config parseConfig() {
    Config c;
    const char* env = std::getenv("GLINT_MUTANT");
    if (!env || !*env) return c;
    const std::string_view s(env);
    if (s.rfind("ladder:", 0) == 0) {
        const std::string_view rest = s.substr(7);
        const std::size_t colon = rest.find(':');
        if (colon == std::string_view::npos) notApplicable("GLINT_MUTANT=" + std::string(s) + ": expected ladder:<param>:<±k>");
        const std::string_view param = rest.substr(0, colon);
        const std::string kText(rest.substr(colon + 1));
        char* end = nullptr;
        const long k = std::strtol(kText.c_str(), &end, 10);
        if (kText.empty() || (kText[0] != '+' && kText[0] != '-') || *end || k == 0 || std::labs(k) > 60)
            notApplicable("GLINT_MUTANT=" + std::string(s) + ": k must be written with its sign, 1 ≤ |k| ≤ 60");
        for (const LadderInfo& l : kLadders)
            if (param == l.name) {
                c.ladder = true;
                c.ladderId = l.id;
            }
        if (!c.ladder) notApplicable("GLINT_MUTANT=" + std::string(s) + ": no such ladder");
        const double step = std::ldexp(1.0, -int(std::labs(k)));
        c.factor = k > 0 ? 1 + step : 1 - step;
        c.angle = k > 0 ? step : -step;
        return c;
    }
    for (const MutantInfo& m : kMutants)
        if (s == m.name) {
            c.mutant = true;
            c.id = m.id;
        }
    if (!c.mutant) notApplicable("GLINT_MUTANT=" + std::string(s) + ": no such mutant");
    return c;
}

const Config& config() {
    static const Config c = parseConfig();
    return c;
}

// The driver's functions behind the wrappers.
struct Real {
    decltype(&::glLightfv) Lightfv = nullptr;
    decltype(&::glLightf) Lightf = nullptr;
    decltype(&::glLightModelfv) LightModelfv = nullptr;
    decltype(&::glLightModeli) LightModeli = nullptr;
    decltype(&::glMaterialfv) Materialfv = nullptr;
    decltype(&::glMaterialf) Materialf = nullptr;
    decltype(&::glColorMaterial) ColorMaterial = nullptr;
    decltype(&::glEnable) Enable = nullptr;
    decltype(&::glDisable) Disable = nullptr;
    decltype(&::glShadeModel) ShadeModel = nullptr;
    decltype(&::glFrontFace) FrontFace = nullptr;
    decltype(&::glViewport) Viewport = nullptr;
    decltype(&::glMatrixMode) MatrixMode = nullptr;
    decltype(&::glLoadMatrixd) LoadMatrixd = nullptr;
    decltype(&::glLoadIdentity) LoadIdentity = nullptr;
    decltype(&::glBegin) Begin = nullptr;
    decltype(&::glEnd) End = nullptr;
    decltype(&::glColor4d) Color4d = nullptr;
    decltype(&::glNormal3d) Normal3d = nullptr;
    decltype(&::glVertex3d) Vertex3d = nullptr;
    decltype(&::glClearColor) ClearColor = nullptr;
    decltype(&::glClear) Clear = nullptr;
    decltype(&::glFinish) Finish = nullptr;
    decltype(&::glReadPixels) ReadPixels = nullptr;
    PFNGLPROVOKINGVERTEXPROC ProvokingVertex = nullptr;
    PFNGLCREATESHADERPROC CreateShader = nullptr;
    PFNGLSHADERSOURCEPROC ShaderSource = nullptr;
    PFNGLUSEPROGRAMPROC UseProgram = nullptr;
    PFNGLGETUNIFORMLOCATIONPROC GetUniformLocation = nullptr;
    PFNGLUNIFORM1IPROC Uniform1i = nullptr;
} real;

// What the wrappers remember of the calls so far.
struct Tracked {
    std::array<std::array<GLfloat, 4>, 8> lightDiffuse{};
    std::map<GLenum, std::array<GLfloat, 4>> frontMaterial;  // pname → last front (or both-face) value
    GLfloat frontShininess = 0;
    GLenum matrixMode = GL_MODELVIEW;
    std::array<GLdouble, 16> modelview{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    bool inBegin = false;
    int verticesInBegin = 0, colorsInBegin = 0;
    std::array<GLfloat, 4> clearColor{0, 0, 0, 0};
    bool drawnSinceFinish = false;
    // OSMesa's colour buffer (OSMesaMakeCurrent); null for an EGL context.
    void* buffer = nullptr;
    GLenum bufferType = 0;
    GLsizei bufferWidth = 0, bufferHeight = 0;
    std::map<GLuint, GLenum> shaderTypes;
    GLuint program = 0;
    std::map<std::pair<GLuint, GLint>, std::string> uniformNames;
    GLint deferredFrontLoc = -1;  // colour_material_face_swapped: uColorMaterialFront held back
    GLint deferredFront = 0;
} state;

int lightIndex(GLenum light) { return int(light) - int(GL_LIGHT0); }

// v rotated by `angle` about the fixed oblique axis (1,2,3)/√14 (Rodrigues): no catalogue normal
// is parallel to it, so every normal moves.
void rotate(double& x, double& y, double& z, double angle) {
    const double n = std::sqrt(14.0), ax = 1 / n, ay = 2 / n, az = 3 / n;
    const double c = std::cos(angle), s = std::sin(angle);
    const double dot = ax * x + ay * y + az * z;
    const double cx = ay * z - az * y, cy = az * x - ax * z, cz = ax * y - ay * x;
    const double rx = x * c + cx * s + ax * dot * (1 - c);
    const double ry = y * c + cy * s + ay * dot * (1 - c);
    const double rz = z * c + cz * s + az * dot * (1 - c);
    x = rx;
    y = ry;
    z = rz;
}
constexpr double kDegree = 3.14159265358979323846 / 180;

// ---- state -------------------------------------------------------------------------------------

void GLAPIENTRY wrapLightfv(GLenum light, GLenum pname, const GLfloat* params) {
    const Config& c = config();
    std::array<GLfloat, 4> v{};
    const int n = pname == GL_SPOT_DIRECTION ? 3
                  : (pname == GL_AMBIENT || pname == GL_DIFFUSE || pname == GL_SPECULAR || pname == GL_POSITION) ? 4
                                                                                                                  : 1;
    std::copy(params, params + n, v.begin());
    const int i = lightIndex(light);
    const auto scaleRgb = [&](double f) {
        for (int j = 0; j < 3; ++j) v[j] = GLfloat(double(v[j]) * f);
    };
    switch (pname) {
        case GL_AMBIENT:
            if (c.is(MutantId::lightAmbientDropped)) v = {0, 0, 0, 1};
            break;
        case GL_DIFFUSE:
            if (c.isLadder(LadderId::lightDiffuse)) scaleRgb(c.factor);
            if (i >= 0 && i < 8) state.lightDiffuse[std::size_t(i)] = v;
            break;
        case GL_SPECULAR:
            if (c.is(MutantId::lightSpecularDropped)) v = {0, 0, 0, 1};
            if (c.is(MutantId::lightSpecularFromDiffuse) && i >= 0 && i < 8) v = state.lightDiffuse[std::size_t(i)];
            if (c.isLadder(LadderId::lightSpecular)) scaleRgb(c.factor);
            break;
        case GL_POSITION:
            if (v[3] != 0) {
                if (c.is(MutantId::positionalAsDirectional)) v = {v[0] / v[3], v[1] / v[3], v[2] / v[3], 0};
                if (c.is(MutantId::lightPositionMoved)) v[0] += 0.05f * v[3];
                if (c.isLadder(LadderId::lightPosition)) scaleRgb(c.factor);
            }
            break;
        case GL_SPOT_DIRECTION:
            if (c.is(MutantId::spotDirectionIgnored)) v = {0, 0, -1, 0};
            if (c.is(MutantId::spotDirectionRotated)) {
                double x = v[0], y = v[1], z = v[2];
                rotate(x, y, z, kDegree);
                v = {GLfloat(x), GLfloat(y), GLfloat(z), 0};
            }
            break;
        default: break;
    }
    real.Lightfv(light, pname, v.data());
    if (c.is(MutantId::light1DiffuseToLight0) && pname == GL_DIFFUSE && i == 1) real.Lightfv(GL_LIGHT0, pname, v.data());
}

void GLAPIENTRY wrapLightf(GLenum light, GLenum pname, GLfloat param) {
    const Config& c = config();
    double p = param;
    switch (pname) {
        case GL_CONSTANT_ATTENUATION:
            if (c.is(MutantId::attenuationK0Ignored)) p = 1;
            break;
        case GL_LINEAR_ATTENUATION:
            if (c.is(MutantId::attenuationK1Dropped)) p = 0;
            if (c.isLadder(LadderId::attenuationLinear)) p *= c.factor;
            break;
        case GL_QUADRATIC_ATTENUATION:
            if (c.is(MutantId::attenuationK2Dropped)) p = 0;
            break;
        case GL_SPOT_EXPONENT:
            if (c.is(MutantId::spotExponentIgnored)) p = 0;
            if (c.isLadder(LadderId::spotExponent)) p = std::min(p * c.factor, 128.0);  // GL's range [0, 128]
            break;
        case GL_SPOT_CUTOFF:
            if (c.is(MutantId::spotCutoffIgnored)) p = 180;
            break;
        default: break;
    }
    real.Lightf(light, pname, GLfloat(p));
}

void GLAPIENTRY wrapLightModelfv(GLenum pname, const GLfloat* params) {
    std::array<GLfloat, 4> v{};
    const int n = pname == GL_LIGHT_MODEL_AMBIENT ? 4 : 1;
    std::copy(params, params + n, v.begin());
    if (pname == GL_LIGHT_MODEL_AMBIENT && config().is(MutantId::globalAmbientDropped)) v = {0, 0, 0, 1};
    real.LightModelfv(pname, v.data());
}

void GLAPIENTRY wrapLightModeli(GLenum pname, GLint param) {
    const Config& c = config();
    if (pname == GL_LIGHT_MODEL_LOCAL_VIEWER && c.is(MutantId::localViewerIgnored)) param = GL_FALSE;
    if (pname == GL_LIGHT_MODEL_LOCAL_VIEWER && c.is(MutantId::localViewerForced)) param = GL_TRUE;
    if (pname == GL_LIGHT_MODEL_TWO_SIDE && c.is(MutantId::twoSideIgnored)) param = GL_FALSE;
    if (pname == GL_LIGHT_MODEL_COLOR_CONTROL && c.is(MutantId::separateSpecularIgnored)) param = GL_SINGLE_COLOR;
    real.LightModeli(pname, param);
}

void GLAPIENTRY wrapMaterialfv(GLenum face, GLenum pname, const GLfloat* params) {
    const Config& c = config();
    std::array<GLfloat, 4> v{};
    std::copy(params, params + (pname == GL_SHININESS ? 1 : 4), v.begin());
    if (face != GL_BACK) state.frontMaterial[pname] = v;
    if (pname == GL_EMISSION && c.is(MutantId::materialEmissionDropped)) v = {0, 0, 0, 1};
    if (pname == GL_AMBIENT && c.is(MutantId::materialAmbientDropped)) v = {0, 0, 0, 1};
    if (pname == GL_SPECULAR && c.is(MutantId::materialSpecularDropped)) v = {0, 0, 0, 1};
    if (pname == GL_DIFFUSE && c.is(MutantId::diffuseAlphaIgnored)) v[3] = 1;
    if (face == GL_BACK && c.is(MutantId::backMaterialFromFront)) {
        const auto f = state.frontMaterial.find(pname);
        if (f != state.frontMaterial.end()) v = f->second;
    }
    if (face == GL_BACK && c.is(MutantId::frontMaterialFromBack)) face = GL_FRONT_AND_BACK;
    real.Materialfv(face, pname, v.data());
}

void GLAPIENTRY wrapMaterialf(GLenum face, GLenum pname, GLfloat param) {
    const Config& c = config();
    double p = param;
    if (pname == GL_SHININESS) {
        if (face != GL_BACK) state.frontShininess = param;
        if (c.is(MutantId::shininessIgnored)) p = 0;
        if (c.isLadder(LadderId::shininess)) p = std::min(p * c.factor, 128.0);  // GL's range [0, 128]
        if (face == GL_BACK && c.is(MutantId::backMaterialFromFront)) p = state.frontShininess;
    }
    if (face == GL_BACK && c.is(MutantId::frontMaterialFromBack)) face = GL_FRONT_AND_BACK;
    real.Materialf(face, pname, GLfloat(p));
}

GLenum wrongColorMaterialMode(GLenum mode) {
    switch (mode) {
        case GL_AMBIENT_AND_DIFFUSE: return GL_DIFFUSE;
        case GL_DIFFUSE: return GL_AMBIENT_AND_DIFFUSE;
        case GL_AMBIENT: return GL_DIFFUSE;
        case GL_EMISSION: return GL_AMBIENT;
        case GL_SPECULAR: return GL_DIFFUSE;
        default: return mode;
    }
}
// The same map on the Phong program's uColorMaterialMode (0 emission, 1 ambient, 2 diffuse,
// 3 specular, 4 ambient and diffuse: phong_program.cpp).
GLint wrongColorMaterialModeIndex(GLint m) {
    constexpr std::array<GLint, 5> to{1, 2, 4, 2, 2};
    return m >= 0 && m < 5 ? to[std::size_t(m)] : m;
}

void GLAPIENTRY wrapColorMaterial(GLenum face, GLenum mode) {
    const Config& c = config();
    if (c.is(MutantId::colorMaterialFaceSwapped))
        face = face == GL_FRONT ? GL_BACK : GL_FRONT;  // FRONT_AND_BACK → FRONT as well
    if (c.is(MutantId::colorMaterialModeWrong)) mode = wrongColorMaterialMode(mode);
    real.ColorMaterial(face, mode);
}

void GLAPIENTRY wrapEnable(GLenum cap) {
    const Config& c = config();
    if ((cap == GL_COLOR_MATERIAL && c.is(MutantId::colorMaterialIgnored)) ||
        (cap == GL_NORMALIZE && c.is(MutantId::normalizeIgnored)) ||
        (cap == GL_RESCALE_NORMAL && c.is(MutantId::rescaleNormalIgnored)) ||
        (cap == GL_LIGHT1 && c.is(MutantId::light1Disabled)) || (cap == GL_LIGHTING && c.is(MutantId::lightingIgnored)) ||
        (cap == GL_CULL_FACE && c.is(MutantId::cullFaceIgnored)) ||
        (cap == GL_DEPTH_TEST && c.is(MutantId::depthTestIgnored)))
        return;
    real.Enable(cap);
}

void GLAPIENTRY wrapDisable(GLenum cap) {
    if (cap == GL_DITHER && config().is(MutantId::ditherKept)) return;  // GL's initial state: enabled
    real.Disable(cap);
}

void GLAPIENTRY wrapShadeModel(GLenum mode) {
    const Config& c = config();
    if (mode == GL_FLAT && c.is(MutantId::flatAsSmooth)) mode = GL_SMOOTH;
    else if (mode == GL_SMOOTH && c.is(MutantId::smoothAsFlat)) mode = GL_FLAT;
    real.ShadeModel(mode);
}

void GLAPIENTRY wrapFrontFace(GLenum mode) {
    if (config().is(MutantId::frontFaceInverted)) mode = mode == GL_CCW ? GL_CW : GL_CCW;
    real.FrontFace(mode);
}

void GLAPIENTRY wrapProvokingVertex(GLenum mode) {
    const Config& c = config();
    if (c.is(MutantId::provokingVertexIgnored)) return;
    if (c.is(MutantId::provokingVertexSwapped))
        mode = mode == GL_FIRST_VERTEX_CONVENTION ? GL_LAST_VERTEX_CONVENTION : GL_FIRST_VERTEX_CONVENTION;
    real.ProvokingVertex(mode);
}

// ---- geometry ----------------------------------------------------------------------------------

void GLAPIENTRY wrapViewport(GLint x, GLint y, GLsizei w, GLsizei h) {
    if (config().is(MutantId::viewportShifted)) x += 1;
    real.Viewport(x, y, w, h);
}

void GLAPIENTRY wrapMatrixMode(GLenum mode) {
    state.matrixMode = mode;
    real.MatrixMode(mode);
}

void GLAPIENTRY wrapLoadMatrixd(const GLdouble* m) {
    if (state.matrixMode == GL_MODELVIEW) std::copy(m, m + 16, state.modelview.begin());
    real.LoadMatrixd(m);
}

void GLAPIENTRY wrapLoadIdentity() {
    if (state.matrixMode == GL_MODELVIEW) state.modelview = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    real.LoadIdentity();
}

void GLAPIENTRY wrapBegin(GLenum mode) {
    state.inBegin = true;
    state.verticesInBegin = state.colorsInBegin = 0;
    state.drawnSinceFinish = true;
    real.Begin(mode);
}

void GLAPIENTRY wrapEnd() {
    state.inBegin = false;
    real.End();
}

void GLAPIENTRY wrapColor4d(GLdouble r, GLdouble g, GLdouble b, GLdouble a) {
    if (state.inBegin && state.colorsInBegin++ > 0 && config().is(MutantId::perVertexColorHeld)) return;
    real.Color4d(r, g, b, a);
}

void GLAPIENTRY wrapNormal3d(GLdouble x, GLdouble y, GLdouble z) {
    const Config& c = config();
    // A = the modelview's upper 3×3, column-major: A(row, col) = m[4 col + row].
    const auto& m = state.modelview;
    const auto a = [&](int row, int col) { return m[std::size_t(4 * col + row)]; };
    if (c.is(MutantId::normalRotated1Deg)) rotate(x, y, z, kDegree);
    if (c.is(MutantId::normalRotatedTenthDeg)) rotate(x, y, z, 0.1 * kDegree);
    if (c.isLadder(LadderId::normalAngle)) rotate(x, y, z, c.angle);
    if (c.is(MutantId::normalNegated)) x = -x, y = -y, z = -z;
    if (c.is(MutantId::normalQuantized)) {
        const auto q = [](double v) { return std::round(std::clamp(v, -1.0, 1.0) * 127) / 127; };
        x = q(x), y = q(y), z = q(z);
    }
    if (c.is(MutantId::normalMatrixM) || c.is(MutantId::normalUntransformed)) {
        // GL transforms n' by A^-T. Sending n' = Aᵀ n makes GL's normal n (untransformed);
        // sending n' = AᵀA n makes it A n (the modelview itself, not its inverse transpose).
        double v[3] = {x, y, z};
        if (c.is(MutantId::normalMatrixM)) {
            double w[3];
            for (int r = 0; r < 3; ++r) w[r] = a(r, 0) * v[0] + a(r, 1) * v[1] + a(r, 2) * v[2];
            std::copy(w, w + 3, v);
        }
        double t[3];
        for (int r = 0; r < 3; ++r) t[r] = a(0, r) * v[0] + a(1, r) * v[1] + a(2, r) * v[2];
        x = t[0], y = t[1], z = t[2];
    }
    real.Normal3d(x, y, z);
}

void GLAPIENTRY wrapVertex3d(GLdouble x, GLdouble y, GLdouble z) {
    if (state.inBegin && state.verticesInBegin++ == 0 && config().is(MutantId::firstVertexNudged)) x += 0.02;
    real.Vertex3d(x, y, z);
}

// ---- shader ------------------------------------------------------------------------------------

struct ShaderEdit {
    MutantId id;
    GLenum stage;
    const char* from;
    const char* to;
};
// Textual edits of phong_program.cpp's sources; each `from` must occur in that stage's source.
constexpr ShaderEdit kShaderEdits[] = {
    {MutantId::noRenormalize, GL_FRAGMENT_SHADER, "vec3 n = safeNormalize(back ? -vNormal : vNormal);",
     "vec3 n = back ? -vNormal : vNormal;"},
    {MutantId::halfwayUnnormalized, GL_FRAGMENT_SHADER, "safeNormalize(vp + vpe)", "(vp + vpe)"},
    {MutantId::phongReflection, GL_FRAGMENT_SHADER, "float nDotH = max(dot(n, safeNormalize(vp + vpe)), 0.0);",
     "float nDotH = max(dot(reflect(-vp, n), vpe), 0.0);"},
    {MutantId::gateRemoved, GL_FRAGMENT_SHADER, "if (nDotVp > 0.0)", "if (true)"},
    {MutantId::diffuseUnclamped, GL_FRAGMENT_SHADER, "max(nDotVp, 0.0) * d.rgb", "nDotVp * d.rgb"},
    {MutantId::powExponentOff, GL_FRAGMENT_SHADER, "lightingPow(nDotH, shininess)", "lightingPow(nDotH, shininess + 1.0)"},
    {MutantId::spotPowDropped, GL_FRAGMENT_SHADER, "lightingPow(cosAngle, gl_LightSource[i].spotExponent)", "1.0"},
    {MutantId::spotCosUnclamped, GL_FRAGMENT_SHADER,
     "max(dot(-vp, safeNormalize(gl_LightSource[i].spotDirection)), 0.0)",
     "dot(-vp, safeNormalize(gl_LightSource[i].spotDirection))"},
    {MutantId::backNormalNotFlipped, GL_FRAGMENT_SHADER, "back ? -vNormal : vNormal", "vNormal"},
    {MutantId::ambientUnattenuated, GL_FRAGMENT_SHADER, "sum += scale * lit;",
     "sum += a.rgb * gl_LightSource[i].ambient.rgb + scale * (lit - a.rgb * gl_LightSource[i].ambient.rgb);"},
    {MutantId::distanceNotSquared, GL_FRAGMENT_SHADER, "quadraticAttenuation * dist * dist", "quadraticAttenuation * dist"},
    {MutantId::vertexAlwaysNormalize, GL_VERTEX_SHADER, "if (uNormalize && dot(n, n) > 0.0)", "if (dot(n, n) > 0.0)"},
    {MutantId::infiniteViewerAlways, GL_FRAGMENT_SHADER, "uLocalViewer ? safeNormalize(-vEye) : vec3(0.0, 0.0, 1.0)",
     "vec3(0.0, 0.0, 1.0)"},
};

GLuint GLAPIENTRY wrapCreateShader(GLenum type) {
    const GLuint s = real.CreateShader(type);
    state.shaderTypes[s] = type;
    return s;
}

void GLAPIENTRY wrapShaderSource(GLuint shader, GLsizei count, const GLchar* const* strings, const GLint* lengths) {
    const Config& c = config();
    const ShaderEdit* edit = nullptr;
    for (const ShaderEdit& e : kShaderEdits)
        if (c.is(e.id)) edit = &e;
    const auto type = state.shaderTypes.find(shader);
    if (!edit || type == state.shaderTypes.end() || type->second != edit->stage) {
        real.ShaderSource(shader, count, strings, lengths);
        return;
    }
    std::string source;
    for (GLsizei i = 0; i < count; ++i)
        source.append(strings[i], lengths && lengths[i] >= 0 ? std::size_t(lengths[i]) : std::strlen(strings[i]));
    const std::size_t at = source.find(edit->from);
    if (at == std::string::npos)
        notApplicable(std::string(kMutants[std::size_t(edit->id)].name) + ": \"" + edit->from +
                      "\" is not in the program's source");
    source.replace(at, std::strlen(edit->from), edit->to);
    const GLchar* text = source.c_str();
    real.ShaderSource(shader, 1, &text, nullptr);
}

void GLAPIENTRY wrapUseProgram(GLuint program) {
    state.program = program;
    real.UseProgram(program);
}

GLint GLAPIENTRY wrapGetUniformLocation(GLuint program, const GLchar* name) {
    const GLint loc = real.GetUniformLocation(program, name);
    if (loc >= 0) state.uniformNames[{program, loc}] = name;
    return loc;
}

// The Phong program's uniforms mirror GL state it cannot read (phong_program.cpp): a state
// mutant changes them as it changes that state.
void GLAPIENTRY wrapUniform1i(GLint loc, GLint v) {
    const Config& c = config();
    const auto found = state.uniformNames.find({state.program, loc});
    const std::string_view name = found == state.uniformNames.end() ? std::string_view() : found->second;
    if (name == "uLocalViewer" && c.is(MutantId::localViewerIgnored)) v = 0;
    if (name == "uLocalViewer" && c.is(MutantId::localViewerForced)) v = 1;
    if (name == "uTwoSide" && c.is(MutantId::twoSideIgnored)) v = 0;
    if (name == "uSeparateSpecular" && c.is(MutantId::separateSpecularIgnored)) v = 0;
    if (name == "uNormalize" && c.is(MutantId::normalizeIgnored)) v = 0;
    if (name == "uRescale" && c.is(MutantId::rescaleNormalIgnored)) v = 0;
    if (name == "uNumLights" && c.is(MutantId::light1Disabled)) v = std::min(v, 1);
    if ((name == "uColorMaterialFront" || name == "uColorMaterialBack") && c.is(MutantId::colorMaterialIgnored)) v = 0;
    if (name == "uColorMaterialMode" && c.is(MutantId::colorMaterialModeWrong)) v = wrongColorMaterialModeIndex(v);
    if (c.is(MutantId::colorMaterialFaceSwapped)) {
        // glColorMaterial's map (FRONT ↔ BACK, FRONT_AND_BACK → FRONT) on the pair (front, back)
        // = (face ≠ BACK, face ≠ FRONT): front' = back, back' = front ∧ ¬back. The program sets
        // uColorMaterialFront first: it is held until uColorMaterialBack arrives.
        if (name == "uColorMaterialFront") {
            state.deferredFrontLoc = loc;
            state.deferredFront = v;
            return;
        }
        if (name == "uColorMaterialBack" && state.deferredFrontLoc >= 0) {
            const GLint front = state.deferredFront, back = v;
            real.Uniform1i(state.deferredFrontLoc, back);
            state.deferredFrontLoc = -1;
            v = front && !back;
        }
    }
    real.Uniform1i(loc, v);
}

// ---- framebuffer -------------------------------------------------------------------------------

bool isFramebufferMutant(const Config& c) {
    return c.mutant && kMutants[std::size_t(c.id)].cls == MutantClass::framebuffer;
}

float toHalfAndBack(float v) { return float(static_cast<_Float16>(v)); }

// Applies the framebuffer mutant to w×h RGBA pixels (GL_FLOAT or GL_UNSIGNED_BYTE). "Drawn" pixels
// are those that differ from the clear colour: the bias mutants model a shading error, not a clear.
void mutatePixels(void* data, GLenum type, GLsizei w, GLsizei h) {
    const Config& c = config();
    const std::size_t n = std::size_t(w) * std::size_t(h);
    const bool f32 = type == GL_FLOAT;
    if (!f32 && type != GL_UNSIGNED_BYTE) return;
    auto* fp = static_cast<GLfloat*>(data);
    auto* bp = static_cast<GLubyte*>(data);
    std::array<GLubyte, 4> clearBytes{};
    for (int j = 0; j < 4; ++j)
        clearBytes[std::size_t(j)] = GLubyte(std::lround(std::clamp(state.clearColor[std::size_t(j)], 0.0f, 1.0f) * 255));
    const auto drawn = [&](std::size_t i) {
        for (std::size_t j = 0; j < 4; ++j)
            if (f32 ? fp[4 * i + j] != state.clearColor[j] : bp[4 * i + j] != clearBytes[j]) return true;
        return false;
    };
    // Adds `levels`/255 to channel j of pixel i (8-bit: saturating integer levels).
    const auto add = [&](std::size_t i, std::size_t j, int levels, double scale = 1) {
        if (f32) fp[4 * i + j] += GLfloat(levels * scale / 255.0);
        else bp[4 * i + j] = GLubyte(std::clamp(int(bp[4 * i + j]) + levels, 0, 255));
    };
    if (c.is(MutantId::onePixelWrong)) {
        std::size_t best = n;
        double bestD = 0;
        for (std::size_t i = 0; i < n; ++i) {
            if (!drawn(i)) continue;
            const double dx = double(i % std::size_t(w)) - w / 2.0, dy = double(i / std::size_t(w)) - h / 2.0;
            if (best == n || dx * dx + dy * dy < bestD) best = i, bestD = dx * dx + dy * dy;
        }
        if (best < n) add(best, 0, 8);
        return;
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (c.is(MutantId::fp16Storage)) {
            if (f32)
                for (std::size_t j = 0; j < 4; ++j) fp[4 * i + j] = toHalfAndBack(fp[4 * i + j]);
            continue;
        }
        if (!drawn(i)) continue;
        if (c.is(MutantId::bias1e5) && f32)
            for (std::size_t j = 0; j < 3; ++j) fp[4 * i + j] += 1e-5f;
        if (c.is(MutantId::halfLsbRed) && f32) add(i, 0, 1, 0.5);
        if (c.is(MutantId::redPlus1Lsb)) add(i, 0, 1);
        if (c.is(MutantId::greenMinus1Lsb)) add(i, 1, -1);
        if (c.is(MutantId::alphaMinus1Lsb)) add(i, 3, -1);
    }
}

void GLAPIENTRY wrapClearColor(GLfloat r, GLfloat g, GLfloat b, GLfloat a) {
    state.clearColor = {r, g, b, a};
    real.ClearColor(r, g, b, a);
}

void GLAPIENTRY wrapClear(GLbitfield mask) {
    state.drawnSinceFinish = true;
    real.Clear(mask);
}

// OSMesa renders into the client's buffer; after glFinish it holds the frame glint reads.
void GLAPIENTRY wrapFinish() {
    real.Finish();
    if (!isFramebufferMutant(config()) || !state.buffer || !state.drawnSinceFinish) return;
    state.drawnSinceFinish = false;
    mutatePixels(state.buffer, state.bufferType, state.bufferWidth, state.bufferHeight);
}

// An EGL context's frame comes back through glReadPixels (OSMesa's never does: it is mutated at
// glFinish instead, once).
void GLAPIENTRY wrapReadPixels(GLint x, GLint y, GLsizei w, GLsizei h, GLenum format, GLenum type, void* data) {
    real.ReadPixels(x, y, w, h, format, type, data);
    if (isFramebufferMutant(config()) && !state.buffer && format == GL_RGBA) mutatePixels(data, type, w, h);
}

// ---- the table of wrapped entry points -----------------------------------------------------------

struct Wrapped {
    const char* name;
    void* wrapper;
    void** real;
};
#define GLINT_WRAP(f) {"gl" #f, reinterpret_cast<void*>(&wrap##f), reinterpret_cast<void**>(&real.f)}
const Wrapped kWrapped[] = {
    GLINT_WRAP(Lightfv),       GLINT_WRAP(Lightf),          GLINT_WRAP(LightModelfv),       GLINT_WRAP(LightModeli),
    GLINT_WRAP(Materialfv),    GLINT_WRAP(Materialf),       GLINT_WRAP(ColorMaterial),      GLINT_WRAP(Enable),
    GLINT_WRAP(Disable),       GLINT_WRAP(ShadeModel),      GLINT_WRAP(FrontFace),          GLINT_WRAP(Viewport),
    GLINT_WRAP(MatrixMode),    GLINT_WRAP(LoadMatrixd),     GLINT_WRAP(LoadIdentity),       GLINT_WRAP(Begin),
    GLINT_WRAP(End),           GLINT_WRAP(Color4d),         GLINT_WRAP(Normal3d),           GLINT_WRAP(Vertex3d),
    GLINT_WRAP(ClearColor),    GLINT_WRAP(Clear),           GLINT_WRAP(Finish),             GLINT_WRAP(ReadPixels),
    GLINT_WRAP(ProvokingVertex), GLINT_WRAP(CreateShader),  GLINT_WRAP(ShaderSource),       GLINT_WRAP(UseProgram),
    GLINT_WRAP(GetUniformLocation), GLINT_WRAP(Uniform1i),
};
#undef GLINT_WRAP

// The wrapper of `name` with `found` (the driver's function) as its target, or `found` itself
// for a function not wrapped or not found.
void* wrap(const char* name, void* found) {
    if (!name || !found) return found;
    for (const Wrapped& w : kWrapped)
        if (std::strcmp(name, w.name) == 0) {
            *w.real = found;
            return w.wrapper;
        }
    return found;
}

template <class Fn> Fn next(const char* symbol) {
    void* p = dlsym(RTLD_NEXT, symbol);
    if (!p) {
        std::fprintf(stderr, "glint-mutation: no %s after the interposer: %s\n", symbol, dlerror());
        std::abort();
    }
    return reinterpret_cast<Fn>(p);
}

}  // namespace

extern "C" {

__attribute__((visibility("default"))) OSMESAproc OSMesaGetProcAddress(const char* funcName) {
    static const auto realGet = next<OSMESAproc (*)(const char*)>("OSMesaGetProcAddress");
    config();  // an unknown GLINT_MUTANT stops the run before anything is drawn
    return reinterpret_cast<OSMESAproc>(wrap(funcName, reinterpret_cast<void*>(realGet(funcName))));
}

__attribute__((visibility("default"))) __eglMustCastToProperFunctionPointerType EGLAPIENTRY
eglGetProcAddress(const char* procname) {
    static const auto realGet = next<__eglMustCastToProperFunctionPointerType (*)(const char*)>("eglGetProcAddress");
    config();
    return reinterpret_cast<__eglMustCastToProperFunctionPointerType>(
        wrap(procname, reinterpret_cast<void*>(realGet(procname))));
}

__attribute__((visibility("default"))) GLboolean OSMesaMakeCurrent(OSMesaContext ctx, void* buffer, GLenum type,
                                                                   GLsizei width, GLsizei height) {
    static const auto realMake = next<GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei)>("OSMesaMakeCurrent");
    const GLboolean ok = realMake(ctx, buffer, type, width, height);
    if (ok) {
        state.buffer = buffer;
        state.bufferType = type;
        state.bufferWidth = width;
        state.bufferHeight = height;
    }
    return ok;
}

}  // extern "C"
