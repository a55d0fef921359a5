// The GL calls of a scene, the same on every context (gl_context.h): state in scene order, then
// each batch by the scene's draw path (DrawPath: glBegin … glEnd, client arrays, glDrawElements on
// the batch's distinct vertices, or buffer objects), then glFinish and the colour buffer read back.
//
// Choices the brief leaves open, and why:
// - The projection is loaded with glLoadMatrixd(ExpandedScene::projection) instead of
//   re-issuing glOrtho/glFrustum: both sides then start from the very same double matrix, and GL
//   rounds it to float exactly once, as it would the matrix glOrtho builds.
// - Lights are set as an application sets them: the scene's own position and spot direction,
//   under the modelview the scene implies (ExpandedScene::lightModelviews: the identity for
//   `space = "eye"`, the view for "world", view × the object's transform for "object"), and GL
//   transforms them (GL 2.1 §2.14.2). The reference transforms the same values in double
//   (lightsEye), so a driver that skips or botches this transform is seen.
// - Phong shading runs a GLSL program that reads the same state (phong_program.h).
// - A textured object's texture is uploaded before its batch (glTexImage2D, GL_RGBA8 from RGBA
//   unsigned bytes with unpack alignment 1, GL_NEAREST for both filters: the default minification
//   filter needs mipmaps, without which the texture is incomplete), GL_TEXTURE_2D enabled for that
//   batch only, and each vertex's coordinate issued on every path (glTexCoord2d, or a
//   texture-coordinate array).
#include "gl_common.h"
#include "phong_program.h"

#include <glm/gtc/type_ptr.hpp>

#include <array>
#include <map>
#include <optional>
#include <vector>

namespace glint::suite {

namespace {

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

}  // namespace

void checkGl(const GlApi& gl, std::string_view site) {
    std::string codes;
    for (int i = 0; i < 16; ++i) {
        const GLenum e = gl.GetError();
        if (e == GL_NO_ERROR) break;
        if (!codes.empty()) codes += ", ";
        codes += fmt::format("{} (0x{:04X})", glErrorName(e), unsigned(e));
    }
    if (!codes.empty()) throw BackendError(fmt::format("GL error {} after {}", codes, site));
}

std::string glString(const GlApi& gl, GLenum e) {
    const auto* s = reinterpret_cast<const char*>(gl.GetString(e));
    return s ? s : "";
}

namespace {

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

// A batch's vertices as the three arrays glVertexPointer, glNormalPointer and glColorPointer read
// (GL_DOUBLE: GL converts them as it converts glVertex3d's arguments), and the indices that
// draw them. `shared`: each distinct vertex (position, normal, colour and material state all
// equal) once, and an index per vertex of the batch, as an application's indexed mesh shares its
// corners; otherwise the vertices in order and no indices. `materialOf`: the material state of
// each array element (DrawBatch::materialOf), empty without material changes.
struct VertexArrays {
    std::vector<GLdouble> positions, normals, colors, texcoords;
    std::vector<GLuint> indices;
    std::vector<std::uint32_t> materialOf;
    [[nodiscard]] std::size_t vertexCount() const { return positions.size() / 3; }

    VertexArrays(const DrawBatch& batch, bool shared) {
        std::map<std::array<double, 13>, GLuint> seen;
        for (std::size_t i = 0; i < batch.vertices.size(); ++i) {
            const Vertex& v = batch.vertices[i];
            const std::uint32_t material = batch.materialOf.empty() ? 0 : batch.materialOf[i];
            const std::array<double, 13> key{v.position.x, v.position.y, v.position.z, v.normal.x,
                                             v.normal.y,   v.normal.z,   v.color.r,    v.color.g,
                                             v.color.b,    v.color.a,    v.texcoord.x, v.texcoord.y,
                                             double(material)};
            if (shared) {
                const auto [it, added] = seen.try_emplace(key, GLuint(seen.size()));
                indices.push_back(it->second);
                if (!added) continue;
            }
            positions.insert(positions.end(), key.begin(), key.begin() + 3);
            normals.insert(normals.end(), key.begin() + 3, key.begin() + 6);
            colors.insert(colors.end(), key.begin() + 6, key.begin() + 10);
            texcoords.insert(texcoords.end(), key.begin() + 10, key.begin() + 12);
            if (!batch.materialOf.empty()) materialOf.push_back(material);
        }
    }
};

template <class T> GLsizeiptr bytes(const std::vector<T>& v) { return GLsizeiptr(v.size() * sizeof(T)); }

class GlSceneBackend final : public Backend {
public:
    explicit GlSceneBackend(std::unique_ptr<GlContext> context)
        : context_(std::move(context)), gl_(context_->api()) {
        readLimits();
    }
    ~GlSceneBackend() override {
        if (program_) gl_.DeleteProgram(program_);
        if (buffers_[0]) gl_.DeleteBuffers(2, buffers_.data());
        if (texture_) gl_.DeleteTextures(1, &texture_);
    }
    GlSceneBackend(const GlSceneBackend&) = delete;
    GlSceneBackend& operator=(const GlSceneBackend&) = delete;

    [[nodiscard]] std::string name() const override { return context_->name(); }
    [[nodiscard]] std::string renderer() const override { return context_->renderer(); }
    [[nodiscard]] std::string glVersion() const override { return context_->version(); }

    void render(const SceneDesc& scene, const ExpandedScene& expanded, GlImage& out) override {
        if (scene.width <= 0 || scene.height <= 0)
            throw std::invalid_argument(fmt::format("scene size {}×{} is not positive", scene.width, scene.height));
        context_->bindFramebuffer(scene.width, scene.height, scene.framebuffer == FramebufferFormat::rgba8);
        checkGl(gl_, "binding the framebuffer");
        resetState();
        checkGl(gl_, "state reset");
        setState(scene, expanded);
        checkGl(gl_, "state setup (viewport, clear, enables, projection, light model, lights, colour material)");
        for (std::size_t b = 0; b < expanded.batches.size(); ++b) {
            drawBatch(expanded.batches[b], scene.drawPath);
            checkGl(gl_, fmt::format("batch {} (glMaterial, glLoadMatrixd, texture, {})", b, pathCalls(scene.drawPath)));
        }
        gl_.Finish();
        checkGl(gl_, "glFinish");
        context_->readColor(out.color);
        checkGl(gl_, "reading the colour buffer");
        out.renderer = context_->renderer();
        out.version = context_->version();
        out.subpixelBits = subpixelBits_;
    }

private:
    void readLimits() {
        gl_.GetIntegerv(GL_SUBPIXEL_BITS, &subpixelBits_);
        checkGl(gl_, "context creation");
    }

    // The context is reused across scenes: undo what a previous scene may have enabled.
    void resetState() {
        if (program_) gl_.UseProgram(0);
        for (int i = 0; i < kMaxLights; ++i) gl_.Disable(GLenum(GL_LIGHT0 + i));
        for (GLenum cap : {GL_LIGHTING, GL_NORMALIZE, GL_RESCALE_NORMAL, GL_DEPTH_TEST, GL_CULL_FACE,
                           GL_COLOR_MATERIAL, GL_BLEND, GL_DITHER, GL_TEXTURE_2D})
            gl_.Disable(cap);
        for (GLenum array : {GL_VERTEX_ARRAY, GL_NORMAL_ARRAY, GL_COLOR_ARRAY, GL_TEXTURE_COORD_ARRAY})
            gl_.DisableClientState(array);
        gl_.BindBuffer(GL_ARRAY_BUFFER, 0);
        gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
    }

    static const char* pathCalls(DrawPath path) {
        switch (path) {
            case DrawPath::immediate: return "glBegin … glEnd";
            case DrawPath::arrays: return "client arrays, glDrawArrays";
            case DrawPath::elements: return "client arrays, glDrawElements";
            case DrawPath::vbo: return "buffer objects, glDrawRangeElements";
        }
        return "?";
    }

    void setState(const SceneDesc& scene, const ExpandedScene& expanded) {
        gl_.Viewport(0, 0, scene.width, scene.height);
        gl_.ClearColor(GLfloat(scene.background.r), GLfloat(scene.background.g), GLfloat(scene.background.b),
                       GLfloat(scene.background.a));
        gl_.ClearDepth(1.0);
        gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

        gl_.ShadeModel(scene.shadeModel == ShadeModel::flat ? GL_FLAT : GL_SMOOTH);
        if (scene.lighting) gl_.Enable(GL_LIGHTING);
        if (scene.normalize) gl_.Enable(GL_NORMALIZE);
        if (scene.rescaleNormal) gl_.Enable(GL_RESCALE_NORMAL);
        if (scene.depthTest) {
            gl_.Enable(GL_DEPTH_TEST);
            gl_.DepthFunc(GL_LESS);
        }
        gl_.FrontFace(scene.frontFace == FrontFace::ccw ? GL_CCW : GL_CW);
        if (scene.cullFace != CullFace::none) {
            gl_.Enable(GL_CULL_FACE);
            gl_.CullFace(scene.cullFace == CullFace::front  ? GL_FRONT
                         : scene.cullFace == CullFace::back ? GL_BACK
                                                            : GL_FRONT_AND_BACK);
        }
        if (gl_.ProvokingVertex) {
            gl_.ProvokingVertex(scene.provokingVertex == ProvokingVertex::first ? GL_FIRST_VERTEX_CONVENTION
                                                                               : GL_LAST_VERTEX_CONVENTION);
        } else if (scene.provokingVertex == ProvokingVertex::first) {
            throw BackendError(fmt::format("{}: the scene asks for the first-vertex convention and {} has no "
                                           "glProvokingVertex (GL 3.2 / ARB_provoking_vertex)",
                                           name(), renderer()));
        }

        gl_.MatrixMode(GL_PROJECTION);
        gl_.LoadMatrixd(glm::value_ptr(expanded.projection));
        gl_.MatrixMode(GL_MODELVIEW);
        gl_.LoadIdentity();

        gl_.LightModelfv(GL_LIGHT_MODEL_AMBIENT, f4(scene.lightModel.ambient).data());
        gl_.LightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, scene.lightModel.localViewer ? GL_TRUE : GL_FALSE);
        gl_.LightModeli(GL_LIGHT_MODEL_TWO_SIDE, scene.lightModel.twoSide ? GL_TRUE : GL_FALSE);
        gl_.LightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, scene.lightModel.colorControl == ColorControl::separateSpecular
                                                          ? GL_SEPARATE_SPECULAR_COLOR
                                                          : GL_SINGLE_COLOR);
        if (expanded.lightsEye.size() > std::size_t(kMaxLights))
            throw std::invalid_argument(fmt::format("{} lights, GL has {}", expanded.lightsEye.size(), kMaxLights));
        if (expanded.lightModelviews.size() != scene.lights.size() || expanded.lightsEye.size() != scene.lights.size())
            throw std::invalid_argument("the expanded scene is not this scene's: its lights differ");
        for (std::size_t i = 0; i < expanded.lightsEye.size(); ++i) {
            const auto id = GLenum(GL_LIGHT0 + GLenum(i));
            // A reused context may hold an earlier scene's light i: every parameter is set.
            gl_.LoadMatrixd(glm::value_ptr(expanded.lightModelviews[i]));
            setLight(id, scene.lights[i]);
            gl_.Enable(id);
        }
        gl_.LoadIdentity();
        gl_.ColorMaterial(glFace(scene.colorMaterial.face), glColorMaterialMode(scene.colorMaterial.mode));
        if (scene.colorMaterial.enabled) gl_.Enable(GL_COLOR_MATERIAL);
        gl_.PointSize(1.0f);

        if (scene.shadeModel == ShadeModel::phong && scene.lighting) {
            if (!program_) program_ = buildPhongProgram(gl_, name());
            usePhongProgram(gl_, program_, scene, int(expanded.lightsEye.size()));
            phong_ = true;
        } else {
            phong_ = false;
        }
    }

    // The batch's texture bound and GL_TEXTURE_2D enabled, or GL_TEXTURE_2D disabled (and, under
    // the Phong program, its uniform saying so).
    void setTexture(const DrawBatch& batch) {
        const std::optional<TextureDesc>& t = batch.texture;
        if (phong_) setPhongTexture(gl_, program_, t ? &*t : nullptr);
        if (!t) {
            gl_.Disable(GL_TEXTURE_2D);
            return;
        }
        if (t->texels.size() != std::size_t(t->width) * std::size_t(t->height))
            throw std::invalid_argument("batch: a texture whose texels do not fill its size");
        if (!texture_) gl_.GenTextures(1, &texture_);
        gl_.BindTexture(GL_TEXTURE_2D, texture_);
        gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
        gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, t->width, t->height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                       t->texels.data());
        gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        const auto wrap = [](TextureWrap w) { return GLint(w == TextureWrap::repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE); };
        gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap(t->wrapS));
        gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap(t->wrapT));
        gl_.TexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, t->env == TextureEnv::replace ? GL_REPLACE : GL_MODULATE);
        gl_.Enable(GL_TEXTURE_2D);
    }

    void setMaterial(GLenum face, const Material& m) const {
        gl_.Materialfv(face, GL_AMBIENT, f4(m.ambient).data());
        gl_.Materialfv(face, GL_DIFFUSE, f4(m.diffuse).data());
        gl_.Materialfv(face, GL_SPECULAR, f4(m.specular).data());
        gl_.Materialfv(face, GL_EMISSION, f4(m.emission).data());
        gl_.Materialf(face, GL_SHININESS, GLfloat(m.shininess.value()));
    }

    // Under the modelview in force, which GL applies to GL_POSITION and GL_SPOT_DIRECTION.
    void setLight(GLenum id, const LightDesc& desc) const {
        const Light& light = desc.light;
        gl_.Lightfv(id, GL_AMBIENT, f4(light.ambient).data());
        gl_.Lightfv(id, GL_DIFFUSE, f4(light.diffuse).data());
        gl_.Lightfv(id, GL_SPECULAR, f4(light.specular).data());
        gl_.Lightfv(id, GL_POSITION, f4(desc.position).data());
        const std::array<GLfloat, 3> dir{GLfloat(desc.spotDirection.x), GLfloat(desc.spotDirection.y),
                                         GLfloat(desc.spotDirection.z)};
        gl_.Lightfv(id, GL_SPOT_DIRECTION, dir.data());
        gl_.Lightf(id, GL_SPOT_EXPONENT, GLfloat(light.spotExponent.value()));
        gl_.Lightf(id, GL_SPOT_CUTOFF, GLfloat(light.spotCutoff.degrees()));
        gl_.Lightf(id, GL_CONSTANT_ATTENUATION, GLfloat(light.attenuation.constant()));
        gl_.Lightf(id, GL_LINEAR_ATTENUATION, GLfloat(light.attenuation.linear()));
        gl_.Lightf(id, GL_QUADRATIC_ATTENUATION, GLfloat(light.attenuation.quadratic()));
    }

    void drawBatch(const DrawBatch& batch, DrawPath path) {
        if (!batch.materialOf.empty() && batch.materials.empty())
            throw std::invalid_argument("batch: material states without their materials");
        // Always both faces: a face the scene does not distinguish still has the scene's material.
        setMaterial(GL_FRONT, batch.front);
        setMaterial(GL_BACK, batch.back);
        gl_.MatrixMode(GL_MODELVIEW);
        gl_.LoadMatrixd(glm::value_ptr(batch.modelview));
        setTexture(batch);
        const bool points = batch.draw == DrawMode::points || batch.primitive == Primitive::points;
        const GLenum mode = points ? GL_POINTS : glPrimitive(batch.primitive);
        // One colour for the batch: the current colour, which every path reads when no colour
        // array is enabled.
        if (!batch.perVertexColor && !batch.vertices.empty()) {
            const Color& c = batch.vertices.front().color;
            gl_.Color4d(c.r, c.g, c.b, c.a);
        }
        if (batch.vertices.empty()) return;
        if (path == DrawPath::immediate) return drawImmediate(batch, mode);
        const bool shared = path != DrawPath::arrays;
        const VertexArrays arrays(batch, shared);
        std::array<GLsizeiptr, 4> offsets{};
        if (path == DrawPath::vbo) {
            if (!buffers_[0]) gl_.GenBuffers(2, buffers_.data());
            // One array buffer holding positions, then normals, then colours, then texcoords.
            const GLsizeiptr p = bytes(arrays.positions), n = bytes(arrays.normals), c = bytes(arrays.colors),
                             t = bytes(arrays.texcoords);
            gl_.BindBuffer(GL_ARRAY_BUFFER, buffers_[0]);
            gl_.BufferData(GL_ARRAY_BUFFER, p + n + c + t, nullptr, GL_STREAM_DRAW);
            gl_.BufferSubData(GL_ARRAY_BUFFER, 0, p, arrays.positions.data());
            gl_.BufferSubData(GL_ARRAY_BUFFER, p, n, arrays.normals.data());
            gl_.BufferSubData(GL_ARRAY_BUFFER, p + n, c, arrays.colors.data());
            gl_.BufferSubData(GL_ARRAY_BUFFER, p + n + c, t, arrays.texcoords.data());
            offsets = {0, p, p + n, p + n + c};
        }
        enableArrays(arrays, batch.perVertexColor, batch.texture.has_value(), path == DrawPath::vbo ? &offsets : nullptr);
        if (!batch.materialOf.empty()) {
            // glMaterial between vertices cannot be part of one glDraw* call: the elements are
            // sourced one by one with glArrayElement inside glBegin … glEnd, as display lists and
            // applications that change materials per vertex do.
            gl_.Begin(mode);
            std::uint32_t current = 0;
            for (std::size_t k = 0; k < batch.vertices.size(); ++k) {
                const GLuint element = shared ? arrays.indices[k] : GLuint(k);
                changeMaterial(batch, arrays.materialOf[element], current);
                gl_.ArrayElement(GLint(element));
            }
            gl_.End();
        } else if (path == DrawPath::arrays) {
            gl_.DrawArrays(mode, 0, GLsizei(arrays.vertexCount()));
        } else if (path == DrawPath::elements) {
            gl_.DrawElements(mode, GLsizei(arrays.indices.size()), GL_UNSIGNED_INT, arrays.indices.data());
        } else {
            gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers_[1]);
            gl_.BufferData(GL_ELEMENT_ARRAY_BUFFER, bytes(arrays.indices), arrays.indices.data(), GL_STREAM_DRAW);
            gl_.DrawRangeElements(mode, 0, GLuint(arrays.vertexCount() - 1), GLsizei(arrays.indices.size()),
                                  GL_UNSIGNED_INT, nullptr);
        }
        disableArrays();
        gl_.BindBuffer(GL_ARRAY_BUFFER, 0);
        gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
    }

    // glMaterial for both faces inside glBegin … glEnd when the vertex's state is not the current.
    void changeMaterial(const DrawBatch& batch, std::uint32_t state, std::uint32_t& current) const {
        if (state == current) return;
        setMaterial(GL_FRONT, batch.materials[state].front);
        setMaterial(GL_BACK, batch.materials[state].back);
        current = state;
    }

    void drawImmediate(const DrawBatch& batch, GLenum mode) const {
        gl_.Begin(mode);
        std::uint32_t current = 0;
        for (std::size_t k = 0; k < batch.vertices.size(); ++k) {
            const Vertex& v = batch.vertices[k];
            if (!batch.materialOf.empty()) changeMaterial(batch, batch.materialOf[k], current);
            if (batch.perVertexColor) gl_.Color4d(v.color.r, v.color.g, v.color.b, v.color.a);
            if (batch.texture) gl_.TexCoord2d(v.texcoord.x, v.texcoord.y);
            gl_.Normal3d(v.normal.x, v.normal.y, v.normal.z);
            gl_.Vertex3d(v.position.x, v.position.y, v.position.z);
        }
        gl_.End();
    }

    // Points the vertex, normal, (per-vertex colours only) colour and (textured only) texture
    // coordinate arrays at `arrays`, or, with `offsets`, at those offsets into the bound array buffer.
    void enableArrays(const VertexArrays& arrays, bool colors, bool texcoords,
                      const std::array<GLsizeiptr, 4>* offsets) const {
        const auto at = [&](const std::vector<GLdouble>& v, std::size_t k) -> const void* {
            return offsets ? reinterpret_cast<const void*>((*offsets)[k]) : v.data();
        };
        gl_.EnableClientState(GL_VERTEX_ARRAY);
        gl_.VertexPointer(3, GL_DOUBLE, 0, at(arrays.positions, 0));
        gl_.EnableClientState(GL_NORMAL_ARRAY);
        gl_.NormalPointer(GL_DOUBLE, 0, at(arrays.normals, 1));
        if (colors) {
            gl_.EnableClientState(GL_COLOR_ARRAY);
            gl_.ColorPointer(4, GL_DOUBLE, 0, at(arrays.colors, 2));
        }
        if (texcoords) {
            gl_.EnableClientState(GL_TEXTURE_COORD_ARRAY);
            gl_.TexCoordPointer(2, GL_DOUBLE, 0, at(arrays.texcoords, 3));
        }
    }

    void disableArrays() const {
        for (GLenum array : {GL_VERTEX_ARRAY, GL_NORMAL_ARRAY, GL_COLOR_ARRAY, GL_TEXTURE_COORD_ARRAY})
            gl_.DisableClientState(array);
    }

    std::unique_ptr<GlContext> context_;
    const GlApi& gl_;
    GLint subpixelBits_ = 0;
    GLuint program_ = 0;
    bool phong_ = false;    // the scene runs the Phong program
    GLuint texture_ = 0;    // the one texture object, re-specified for each textured batch
    std::array<GLuint, 2> buffers_{};  // the vbo path's array and element buffers
};

}  // namespace

std::unique_ptr<Backend> makeGlBackend(std::unique_ptr<GlContext> context) {
    return std::make_unique<GlSceneBackend>(std::move(context));
}

}  // namespace glint::suite
