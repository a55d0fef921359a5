// [material] (glMaterial, front and back) and [color_material] (glColorMaterial).
#include "parser.h"

namespace glint::suite::loader {

void Parser::materialKeys(const Table& t, Material& m, Material* also) const {
    const auto read = [&](std::string_view key, auto member, auto reader) {
        if (const auto* n = t[key])
            collect([&] {
                const auto v = reader(*n, t.at(key));
                m.*member = v;
                if (also) also->*member = v;
            });
    };
    const auto rgba = [&](const toml::node& n, const std::string& key) { return color(n, key); };
    read("ambient", &Material::ambient, rgba);
    read("diffuse", &Material::diffuse, rgba);
    read("specular", &Material::specular, rgba);
    read("emission", &Material::emission, rgba);
    read("shininess", &Material::shininess,
         [&](const toml::node& n, const std::string& key) { return exponent(n, key, "GL_SHININESS"); });
}

// The keys of a material table are glMaterial(GL_FRONT_AND_BACK, ...) calls, those of its `back`
// sub-table glMaterial(GL_BACK, ...) calls issued after them. `front` and `back` come in holding
// the state those calls modify (GL's defaults, or the scene's material for an object).
void Parser::material(const Table& t, Material& front, Material& back) const {
    checkKeys(t, {"ambient", "diffuse", "specular", "emission", "shininess", "back"}, fmt::format("[{}]", t.path));
    materialKeys(t, front, &back);
    if (const auto* n = t["back"])
        collect([&] {
            const Table b{table(*n, t.at("back"), fmt::format("a table ([{}.back])", t.path)), t.at("back")};
            checkKeys(b, {"ambient", "diffuse", "specular", "emission", "shininess"}, fmt::format("[{}]", b.path));
            materialKeys(b, back);
        });
}

void Parser::colorMaterial(const Table& t, ColorMaterial& cm) const {
    checkKeys(t, {"face", "mode"}, "[color_material]");
    cm.enabled = true;
    if (const auto* n = t["face"])
        collect([&] {
            cm.face = choice<Face>(*n, t.at("face"),
                                   {{"front", Face::front}, {"back", Face::back}, {"front_and_back", Face::frontAndBack}});
        });
    if (const auto* n = t["mode"])
        collect([&] {
            cm.mode = choice<ColorMaterialMode>(*n, t.at("mode"),
                                                {{"emission", ColorMaterialMode::emission},
                                                 {"ambient", ColorMaterialMode::ambient},
                                                 {"diffuse", ColorMaterialMode::diffuse},
                                                 {"specular", ColorMaterialMode::specular},
                                                 {"ambient_and_diffuse", ColorMaterialMode::ambientAndDiffuse}});
        });
}

}  // namespace glint::suite::loader
