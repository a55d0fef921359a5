// The scene's top level (size, framebuffer, GL enables, effects) and the sections it holds, and
// [tolerance].
#include "parser.h"

namespace glint::suite::loader {

SceneDesc Parser::scene(const toml::table& root) {
    const Table top{root, ""};
    checkKeys(top,
              {"description", "size", "framebuffer", "background", "shade_model", "lighting", "normalize",
               "rescale_normal", "depth_test", "front_face", "cull_face", "provoking_vertex", "effects", "camera",
               "light_model", "light", "material", "color_material", "object", "tolerance"},
              "the scene's top level");

    SceneDesc s;
    s.path = file_;
    // Each top-level key is read on its own: one that fails is recorded and the next is read.
    if (const auto* n = top["description"]) collect([&] { s.description = string(*n, "description"); });
    if (const auto* n = top["size"]) {
        collect([&] {
            const toml::array& a = array(*n, "size", "an array of 2 integers [width, height]");
            if (a.size() != 2) expected(*n, "size", "an array of 2 integers [width, height]");
            // The side limit is the loader's, not GL's: say so, so that 100000 is not read as a GL bound.
            const auto side = [&](const toml::node& v, const std::string& key) {
                const std::int64_t i = integer(v, key);
                if (i < 1 || i > kMaxFramebufferSide)
                    fail(v, key, fmt::format("expected a side of 1 to {} pixels (the loader's framebuffer limit), got {}",
                                             kMaxFramebufferSide, i));
                return int(i);
            };
            const bool width = collect([&] { s.width = side(a[0], "size[0]"); });
            const bool height = collect([&] { s.height = side(a[1], "size[1]"); });
            const std::int64_t pixels = std::int64_t(s.width) * s.height;
            if (width && height && pixels > kMaxFramebufferPixels)
                fail(*n, "size",
                     fmt::format("expected width × height ≤ {} pixels (the loader's framebuffer limit), got {} × {} = {}",
                                 kMaxFramebufferPixels, s.width, s.height, pixels));
        });
    }
    if (const auto* n = top["framebuffer"])
        collect([&] {
            s.framebuffer = choice<FramebufferFormat>(
                *n, "framebuffer", {{"float", FramebufferFormat::float32}, {"rgba8", FramebufferFormat::rgba8}});
        });
    if (const auto* n = top["background"]) collect([&] { s.background = unitColor(*n, "background"); });
    if (const auto* n = top["shade_model"])
        shadeModelUnknown_ = !collect([&] {
            s.shadeModel = choice<ShadeModel>(
                *n, "shade_model", {{"flat", ShadeModel::flat}, {"smooth", ShadeModel::smooth}, {"phong", ShadeModel::phong}});
        });
    if (const auto* n = top["lighting"]) lightingUnknown_ = !collect([&] { s.lighting = boolean(*n, "lighting"); });
    if (const auto* n = top["normalize"]) collect([&] { s.normalize = boolean(*n, "normalize"); });
    if (const auto* n = top["rescale_normal"]) collect([&] { s.rescaleNormal = boolean(*n, "rescale_normal"); });
    if (const auto* n = top["depth_test"]) collect([&] { s.depthTest = boolean(*n, "depth_test"); });
    if (const auto* n = top["front_face"])
        collect([&] { s.frontFace = choice<FrontFace>(*n, "front_face", {{"ccw", FrontFace::ccw}, {"cw", FrontFace::cw}}); });
    if (const auto* n = top["cull_face"])
        collect([&] {
            s.cullFace = choice<CullFace>(*n, "cull_face",
                                          {{"none", CullFace::none},
                                           {"front", CullFace::front},
                                           {"back", CullFace::back},
                                           {"front_and_back", CullFace::frontAndBack}});
        });
    if (const auto* n = top["provoking_vertex"])
        collect([&] {
            s.provokingVertex = choice<ProvokingVertex>(
                *n, "provoking_vertex", {{"last", ProvokingVertex::last}, {"first", ProvokingVertex::first}});
        });
    if (const auto* n = top["effects"]) {
        collect([&] {
            const toml::array& a = array(*n, "effects", "an array of strings");
            for (std::size_t i = 0; i < a.size(); ++i)
                collect([&] {
                    std::string e = nonEmptyString(a[i], indexed("effects", i));
                    if (std::find(s.effects.begin(), s.effects.end(), e) != s.effects.end())
                        fail(a[i], indexed("effects", i), fmt::format("expected each effect once, got \"{}\" again", e));
                    s.effects.push_back(std::move(e));
                });
        });
    }
    if (const auto* n = top["camera"])
        collect([&] { camera({table(*n, "camera", "a table ([camera])"), "camera"}, s.camera); });
    if (const auto* n = top["light_model"])
        collect([&] { lightModel({table(*n, "light_model", "a table ([light_model])"), "light_model"}, s.lightModel); });
    const toml::node* objectNode = top["object"];
    objectCountUnknown_ = objectNode && !collect([&] { (void)arrayOfTables(*objectNode, "object"); });
    if (const auto* n = top["light"]) {
        collect([&] {
            const toml::array& a = arrayOfTables(*n, "light");
            const std::size_t objectCount = objectNode && !objectCountUnknown_ ? objectNode->as_array()->size() : 0;
            for (std::size_t i = 0; i < a.size(); ++i) {
                if (i == std::size_t(kMaxLights))
                    fail(a[i], indexed("light", i),
                         fmt::format("expected at most {} lights (GL_LIGHT0..GL_LIGHT7), got {}", kMaxLights, a.size()));
                collect([&] { s.lights.push_back(light({*a[i].as_table(), indexed("light", i)}, int(i), objectCount)); });
            }
        });
    }
    if (const auto* n = top["material"])
        collect([&] {
            material({table(*n, "material", "a table ([material])"), "material"}, s.frontMaterial, s.backMaterial);
        });
    if (const auto* n = top["color_material"])
        collect([&] {
            colorMaterial({table(*n, "color_material", "a table ([color_material])"), "color_material"}, s.colorMaterial);
        });
    // `object` that is not an array of tables was recorded above, once.
    if (objectNode && !objectCountUnknown_) {
        const toml::array& a = *objectNode->as_array();
        for (std::size_t i = 0; i < a.size(); ++i) s.objects.push_back(object({*a[i].as_table(), indexed("object", i)}, s));
    }
    if (const auto* n = top["tolerance"])
        collect([&] { s.tolerance = tolerance({table(*n, "tolerance", "a table ([tolerance])"), "tolerance"}); });
    return s;
}

Tolerance Parser::tolerance(const Table& t) const {
    // A missing key may be an unknown one misspelt: "got none" only when every key is known.
    const bool known = checkKeys(t, {"abs", "reason"}, "[tolerance]");
    Tolerance tol;
    const toml::node* abs = t["abs"];
    const toml::node* reason = t["reason"];
    // A tolerance override must explain itself in the report (DESIGN.md, "Tolerance model").
    if (!reason && known) record(t.t.source(), t.path, "expected a `reason` for the tolerance override, got none");
    if (!abs && known) record(t.t.source(), t.path, "expected `abs` (the per-channel bound), got none");
    if (abs)
        collect([&] {
            tol.abs = real(*abs, t.at("abs"));
            if (!(tol.abs >= 0)) fail(*abs, t.at("abs"), fmt::format("expected a bound ≥ 0, got {}", number(tol.abs)));
        });
    if (reason) collect([&] { tol.reason = nonEmptyString(*reason, t.at("reason")); });
    return tol;
}

}  // namespace glint::suite::loader
