// [[object]]: its transform list, colour, material, and explicit geometry (glBegin/glEnd with
// vertices, normals and colours). A `surface` object's shape is read by surfaces.cpp.
#include "parser.h"

namespace glint::suite::loader {

std::vector<TransformOp> Parser::transform(const toml::node& n, const std::string& key) const {
    const toml::array& a = array(n, key, "an array of { translate | rotate | scale = [...] } tables");
    std::vector<TransformOp> ops;
    // Each entry on its own: a wrong one is recorded and the next is read.
    for (std::size_t i = 0; i < a.size(); ++i) collect([&] {
        const std::string k = indexed(key, i);
        const Table op{table(a[i], k, "a table { translate | rotate | scale = [...] }"), k};
        // An entry with an unknown key is not read: which of the three it means is unknown.
        if (!checkKeys(op, {"translate", "rotate", "scale"}, "a transform")) return;
        if (op.t.size() != 1)
            fail(a[i], k, fmt::format("expected exactly one of translate, rotate, scale per entry, got {} keys", op.t.size()));
        TransformOp t;
        if (const auto* v = op["translate"]) {
            t.kind = TransformOp::Kind::translate;
            t.v = vec3(*v, op.at("translate"));
        } else if (const auto* r = op["rotate"]) {
            t.kind = TransformOp::Kind::rotate;
            const auto p = reals(*r, op.at("rotate"), 4, 4, "[angle_deg, x, y, z]");
            t.angleDeg = p[0];
            t.v = {p[1], p[2], p[3]};
            // glRotate normalizes the axis; a zero axis has no rotation to normalize to.
            if (t.v == glm::dvec3(0.0)) fail(*r, op.at("rotate"), "expected a non-zero rotation axis, got [0, 0, 0]");
            // Non-zero but so small that its length underflows to 0 (found by render_fuzz): glRotate
            // cannot normalize it either.
            if (!(glm::length(t.v) > 0))
                fail(*r, op.at("rotate"), "expected a rotation axis whose length is > 0 in double precision, got one "
                                          "too small to normalize");
        } else {
            const auto* s = op["scale"];
            t.kind = TransformOp::Kind::scale;
            t.v = vec3(*s, op.at("scale"));
            // A zero factor makes the modelview singular: its inverse transpose, which transforms
            // normals, does not exist.
            const toml::array& c = *s->as_array();
            for (int j = 0; j < 3; ++j)
                if (t.v[j] == 0)
                    record(c[std::size_t(j)].source(), indexed(op.at("scale"), std::size_t(j)),
                           "expected a non-zero scale factor (a singular modelview has no normal matrix), got 0");
        }
        ops.push_back(t);
    });
    return ops;
}

ObjectDesc Parser::object(const Table& t, const SceneDesc& scene) const {
    const bool known = checkKeys(t,
              {"primitive", "vertices", "normals", "colors", "color", "transform", "surface", "radius", "radii",
               "major_radius", "minor_radius", "exponents", "balls", "threshold", "grid", "segments", "normal", "draw",
               "material", "material_changes", "texture", "texcoords"},
              "[[object]]");
    ObjectDesc obj;
    const toml::node* vertices = t["vertices"];
    const toml::node* surf = t["surface"];
    // The object's shape is the section the rest of its geometry keys depend on: with both or
    // neither, the loader records that and reads none of them (which keys would belong is unknown).
    bool shape = true;
    if (vertices && surf) {
        const toml::node* later = before(vertices->source().begin, surf->source().begin) ? surf : vertices;
        record(later->source(), t.at(later == surf ? "surface" : "vertices"),
               "expected either `vertices` (explicit geometry) or `surface`, got both");
        shape = false;
    }
    if (!vertices && !surf) {
        if (known) record(t.t.source(), t.path, "expected `vertices` (explicit geometry) or `surface`, got neither");
        shape = false;
    }

    if (const auto* n = t["color"]) collect([&] { obj.color = color(*n, t.at("color")); });
    if (const auto* n = t["transform"]) collect([&] { obj.transform = transform(*n, t.at("transform")); });
    if (const auto* n = t["draw"])
        collect([&] {
            obj.draw = choice<DrawMode>(*n, t.at("draw"), {{"triangles", DrawMode::triangles}, {"points", DrawMode::points}});
        });
    if (const auto* n = t["material"])
        collect([&] {
            Material front = scene.frontMaterial, back = scene.backMaterial;
            material({table(*n, t.at("material"), fmt::format("a table ([{}.material])", t.path)), t.at("material")},
                     front, back);
            obj.frontMaterial = front;
            obj.backMaterial = back;
        });
    if (!shape) return obj;
    // explicitGeometry tells whether the vertex count is known, which material_changes needs.
    bool counted = false;
    if (vertices)
        counted = explicitGeometry(t, obj, scene.lighting, known);
    else
        collect([&] { obj.surface = surface(t, obj, known); });
    if (const auto* n = t["material_changes"]) {
        const std::string key = t.at("material_changes");
        // The Phong program reads the material as uniform state, one value per draw: a change
        // between vertices has no per-fragment meaning there.
        if (surf)
            record(n->source(), key, "expected `material_changes` only with `vertices`, got it with a `surface`");
        else if (scene.shadeModel == ShadeModel::phong && scene.lighting && !shadeModelUnknown_ && !lightingUnknown_)
            record(n->source(), key, "expected `material_changes` only with shade_model \"flat\" or \"smooth\", got \"phong\"");
        else if (counted)
            collect([&] { obj.materialChanges = materialChanges(*n, key, obj.vertices.size()); });
    }
    objectTexture(t, obj, scene);
    return obj;
}

std::vector<MaterialChange> Parser::materialChanges(const toml::node& n, const std::string& key,
                                                    std::size_t vertexCount) const {
    const toml::array& a = array(n, key, "an array of { vertex = i, <material keys> } tables");
    std::vector<MaterialChange> out;
    // Each change on its own; the vertex order is checked against the last change that was read.
    for (std::size_t i = 0; i < a.size(); ++i) collect([&] {
        const std::string k = indexed(key, i);
        const Table c{table(a[i], k, "a table { vertex = i, <material keys> }"), k};
        const bool known = checkKeys(c, {"vertex", "face", "ambient", "diffuse", "specular", "emission", "shininess"},
                                     "a material change");
        MaterialChange m;
        const toml::node* v = c["vertex"];
        if (!v && known) record(a[i].source(), k, "expected `vertex`, the index of the vertex the change comes before, got none");
        const bool placed = v && collect([&] {
            const std::int64_t at = integer(*v, c.at("vertex"));
            if (at < 0 || std::uint64_t(at) >= vertexCount)
                fail(*v, c.at("vertex"), fmt::format("expected a vertex index in [0, {}], got {}", vertexCount - 1, at));
            m.vertex = std::size_t(at);
            if (!out.empty() && m.vertex < out.back().vertex)
                fail(*v, c.at("vertex"),
                     fmt::format("expected changes in vertex order (≥ {}, the previous change's), got {}", out.back().vertex, at));
        });
        if (const auto* f = c["face"])
            collect([&] {
                m.face = choice<Face>(*f, c.at("face"),
                                      {{"front", Face::front}, {"back", Face::back}, {"front_and_back", Face::frontAndBack}});
            });
        // Present, read or not: "got none" is about the keys the change has.
        bool any = false;
        for (std::string_view x : {"ambient", "diffuse", "specular", "emission", "shininess"}) any |= c[x] != nullptr;
        if (const auto* x = c["ambient"]) collect([&] { m.ambient = color(*x, c.at("ambient")); });
        if (const auto* x = c["diffuse"]) collect([&] { m.diffuse = color(*x, c.at("diffuse")); });
        if (const auto* x = c["specular"]) collect([&] { m.specular = color(*x, c.at("specular")); });
        if (const auto* x = c["emission"]) collect([&] { m.emission = color(*x, c.at("emission")); });
        if (const auto* x = c["shininess"]) collect([&] { m.shininess = exponent(*x, c.at("shininess"), "GL_SHININESS"); });
        if (!any && known) record(a[i].source(), k, "expected at least one of ambient, diffuse, specular, emission, shininess, got none");
        if (placed) out.push_back(m);
    });
    return out;
}

// Returns whether the vertex count is known (every vertex read): the checks that count vertices
// run only then, here and in material_changes.
bool Parser::explicitGeometry(const Table& t, ObjectDesc& obj, bool lighting, bool keysKnown) const {
    for (std::string_view k : {"radius", "radii", "major_radius", "minor_radius", "exponents", "balls", "threshold",
                               "grid", "segments"})
        if (const auto* n = t[k]) record(n->source(), t.at(k), fmt::format("expected `{}` only with a `surface`, got it with `vertices`", k));

    bool primitiveRead = true;
    if (const auto* n = t["primitive"])
        primitiveRead = collect([&] {
            obj.primitive = choice<Primitive>(*n, t.at("primitive"),
                                              {{"points", Primitive::points},
                                               {"triangles", Primitive::triangles},
                                               {"triangle_strip", Primitive::triangleStrip},
                                               {"triangle_fan", Primitive::triangleFan},
                                               {"quads", Primitive::quads},
                                               {"quad_strip", Primitive::quadStrip},
                                               {"polygon", Primitive::polygon}});
        });

    const toml::node& vn = *t["vertices"];
    const std::string vkey = t.at("vertices");
    bool counted = collect([&] {
        const toml::array& va = array(vn, vkey, "an array of [x, y, z] vertices");
        if (va.empty()) fail(vn, vkey, "expected at least one vertex, got an empty array");
    });
    if (counted) {
        const toml::array& va = *vn.as_array();
        for (std::size_t i = 0; i < va.size(); ++i)
            counted &= collect([&] { obj.vertices.push_back(vec3(va[i], indexed(vkey, i))); });
    }
    const std::size_t count = obj.vertices.size();

    // What glBegin(mode) can draw completely (GL 2.1 §2.6.1): a count that leaves vertices over
    // would have GL silently drop them, so the scene is wrong.
    const auto requireCount = [&](bool ok, std::string_view rule, std::string_view prim) {
        if (!ok) record(vn.source(), vkey, fmt::format("expected {} for primitive \"{}\", got {} vertices", rule, prim, count));
    };
    if (counted && primitiveRead) switch (obj.primitive) {
        case Primitive::points: break;
        case Primitive::triangles: requireCount(count % 3 == 0, "a multiple of 3 vertices", "triangles"); break;
        case Primitive::triangleStrip: requireCount(count >= 3, "at least 3 vertices", "triangle_strip"); break;
        case Primitive::triangleFan: requireCount(count >= 3, "at least 3 vertices", "triangle_fan"); break;
        case Primitive::quads: requireCount(count % 4 == 0, "a multiple of 4 vertices", "quads"); break;
        case Primitive::quadStrip: requireCount(count >= 4 && count % 2 == 0, "an even number of vertices, at least 4,", "quad_strip"); break;
        case Primitive::polygon: requireCount(count >= 3, "at least 3 vertices", "polygon"); break;
    }

    const toml::node* normals = t["normals"];
    const toml::node* method = t["normal"];
    if (normals) {
        const std::string key = t.at("normals");
        collect([&] {
            const toml::array& a = array(*normals, key, "an array of [x, y, z] normals, one per vertex");
            if (counted && a.size() != count)
                record(normals->source(), key, fmt::format("expected {} normals (one per vertex), got {}", count, a.size()));
            for (std::size_t i = 0; i < a.size(); ++i) collect([&] { obj.normals.push_back(vec3(a[i], indexed(key, i))); });
        });
        obj.normalSource = NormalSource::given;
        // `normals` means normal = "given"; naming another method too is a contradiction.
        if (method && !(method->is_string() && method->as_string()->get() == "given"))
            record(method->source(), t.at("normal"),
                   fmt::format("expected no `normal` (or \"given\") with a `normals` array, got {}", describe(*method)));
    } else if (method) {
        collect([&] {
            obj.normalSource = choice<NormalSource>(*method, t.at("normal"),
                                                    {{"face", NormalSource::face},
                                                     {"newell", NormalSource::newell},
                                                     {"smooth", NormalSource::smooth},
                                                     {"smooth_angle", NormalSource::smoothAngle},
                                                     {"given", NormalSource::given}});
            if (obj.normalSource == NormalSource::given)
                fail(*method, t.at("normal"), "expected a `normals` array with normal = \"given\", got none");
            if (primitiveRead && obj.primitive == Primitive::points)
                fail(*method, t.at("normal"),
                     fmt::format("expected `normals` for primitive \"points\" (points have no faces to compute "
                                 "normals from), got normal = \"{}\"",
                                 method->as_string()->get()));
        });
    } else if (!lighting) {
        // Unlit geometry needs no normals: GL's current normal keeps its initial (0, 0, 1).
        obj.normals.assign(count, glm::dvec3(0.0, 0.0, 1.0));
        obj.normalSource = NormalSource::given;
    } else if (!lightingUnknown_ && keysKnown) {
        record(t.t.source(), t.path,
               "expected `normals` (one per vertex) or `normal` = \"face\" | \"newell\" | \"smooth\" | "
               "\"smooth_angle\", got neither (only unlit scenes, lighting = false, may omit them)");
    }

    if (const auto* n = t["colors"]) {
        const std::string key = t.at("colors");
        if (t["color"]) {
            record(n->source(), key, "expected either `color` (one for the object) or `colors` (per vertex), got both");
        } else {
            collect([&] {
                const toml::array& a = array(*n, key, "an array of colours, one per vertex");
                if (counted && a.size() != count)
                    record(n->source(), key, fmt::format("expected {} colours (one per vertex), got {}", count, a.size()));
                for (std::size_t i = 0; i < a.size(); ++i) collect([&] { obj.colors.push_back(color(a[i], indexed(key, i))); });
            });
        }
    }
    return counted;
}

}  // namespace glint::suite::loader
