// [material] (glMaterial, front and back) and [color_material] (glColorMaterial).
#include "parser.h"

namespace glint::suite::loader {

void Parser::materialKeys(const Table& t, Material& m) const {
    if (const auto* n = t["ambient"]) m.ambient = color(*n, t.at("ambient"));
    if (const auto* n = t["diffuse"]) m.diffuse = color(*n, t.at("diffuse"));
    if (const auto* n = t["specular"]) m.specular = color(*n, t.at("specular"));
    if (const auto* n = t["emission"]) m.emission = color(*n, t.at("emission"));
    if (const auto* n = t["shininess"]) m.shininess = exponent(*n, t.at("shininess"), "GL_SHININESS");
}

// The keys of a material table are glMaterial(GL_FRONT_AND_BACK, ...) calls, those of its `back`
// sub-table glMaterial(GL_BACK, ...) calls issued after them. `front` and `back` come in holding
// the state those calls modify (GL's defaults, or the scene's material for an object).
void Parser::material(const Table& t, Material& front, Material& back) const {
    checkKeys(t, {"ambient", "diffuse", "specular", "emission", "shininess", "back"}, fmt::format("[{}]", t.path));
    materialKeys(t, front);
    materialKeys(t, back);
    if (const auto* n = t["back"]) {
        const Table b{table(*n, t.at("back"), fmt::format("a table ([{}.back])", t.path)), t.at("back")};
        checkKeys(b, {"ambient", "diffuse", "specular", "emission", "shininess"}, fmt::format("[{}]", b.path));
        materialKeys(b, back);
    }
}

void Parser::colorMaterial(const Table& t, ColorMaterial& cm) const {
    checkKeys(t, {"face", "mode"}, "[color_material]");
    cm.enabled = true;
    if (const auto* n = t["face"])
        cm.face = choice<Face>(*n, t.at("face"),
                               {{"front", Face::front}, {"back", Face::back}, {"front_and_back", Face::frontAndBack}});
    if (const auto* n = t["mode"])
        cm.mode = choice<ColorMaterialMode>(*n, t.at("mode"),
                                            {{"emission", ColorMaterialMode::emission},
                                             {"ambient", ColorMaterialMode::ambient},
                                             {"diffuse", ColorMaterialMode::diffuse},
                                             {"specular", ColorMaterialMode::specular},
                                             {"ambient_and_diffuse", ColorMaterialMode::ambientAndDiffuse}});
}

}  // namespace glint::suite::loader
