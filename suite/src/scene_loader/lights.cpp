// [light_model] (glLightModel) and [[light]] (glLight, GL_LIGHT0..GL_LIGHT7).
#include "parser.h"

namespace glint::suite::loader {

void Parser::lightModel(const Table& t, LightModel& lm) const {
    checkKeys(t, {"ambient", "local_viewer", "two_side", "color_control"}, "[light_model]");
    if (const auto* n = t["ambient"]) lm.ambient = color(*n, t.at("ambient"));
    if (const auto* n = t["local_viewer"]) lm.localViewer = boolean(*n, t.at("local_viewer"));
    if (const auto* n = t["two_side"]) lm.twoSide = boolean(*n, t.at("two_side"));
    if (const auto* n = t["color_control"])
        lm.colorControl = choice<ColorControl>(
            *n, t.at("color_control"),
            {{"single", ColorControl::single}, {"separate_specular", ColorControl::separateSpecular}});
}

LightDesc Parser::light(const Table& t, int index, std::size_t objectCount) const {
    checkKeys(t,
              {"position", "space", "object", "ambient", "diffuse", "specular", "spot_direction", "spot_exponent", "spot_cutoff",
               "attenuation"},
              "[[light]]");
    LightDesc d;
    d.light = Light::defaults(index);
    Light& l = d.light;
    if (const auto* n = t["position"]) {
        const std::string key = t.at("position");
        const auto v = reals(*n, key, 4, 4, "[x, y, z, w]");
        d.position = {v[0], v[1], v[2], v[3]};
        // A directional light is its direction: (0, 0, 0, 0) has none, and VP would be 0/0.
        if (v[3] == 0 && v[0] == 0 && v[1] == 0 && v[2] == 0)
            fail(*n, key, "expected a non-zero direction for a directional light (w = 0), got [0, 0, 0, 0]");
    }
    if (const auto* n = t["space"])
        d.space = choice<LightSpace>(*n, t.at("space"),
                                     {{"eye", LightSpace::eye}, {"world", LightSpace::world}, {"object", LightSpace::object}});
    // space = "object": specified under view × that object's transforms, so it moves with it.
    if (const auto* n = t["object"]) {
        const std::string key = t.at("object");
        if (d.space != LightSpace::object) fail(*n, key, "expected `object` only with space = \"object\"");
        const std::int64_t i = integer(*n, key);
        if (i < 0 || std::uint64_t(i) >= objectCount)
            fail(*n, key, fmt::format("expected the index of one of the scene's {} [[object]]s (from 0), got {}",
                                      objectCount, i));
        d.object = std::size_t(i);
    } else if (d.space == LightSpace::object) {
        fail(t.t.source(), t.path, "expected `object`, the index of the [[object]] the light is attached to, got none");
    }
    if (const auto* n = t["ambient"]) l.ambient = color(*n, t.at("ambient"));
    if (const auto* n = t["diffuse"]) l.diffuse = color(*n, t.at("diffuse"));
    if (const auto* n = t["specular"]) l.specular = color(*n, t.at("specular"));
    // The spot direction is normalized by the lighting equation: a zero vector has no direction.
    if (const auto* n = t["spot_direction"]) d.spotDirection = nonZeroVec3(*n, t.at("spot_direction"));
    if (const auto* n = t["spot_exponent"]) l.spotExponent = exponent(*n, t.at("spot_exponent"), "GL_SPOT_EXPONENT");
    if (const auto* n = t["spot_cutoff"]) {
        const std::string key = t.at("spot_cutoff");
        const double v = real(*n, key);
        if (!((v >= 0 && v <= 90) || v == 180))
            fail(*n, key, fmt::format("expected GL_SPOT_CUTOFF in [0, 90] or exactly 180, got {}", number(v)));
        l.spotCutoff = checked(*n, key, [&] { return SpotCutoff(v); });
    }
    if (const auto* n = t["attenuation"]) {
        const std::string key = t.at("attenuation");
        const auto v = reals(*n, key, 3, 3, "[constant, linear, quadratic]");
        const toml::array& a = *n->as_array();
        for (std::size_t i = 0; i < 3; ++i)
            if (!(v[i] >= 0))
                fail(a[i], indexed(key, i), fmt::format("expected an attenuation coefficient ≥ 0, got {}", number(v[i])));
        l.attenuation = checked(*n, key, [&] { return Attenuation(v[0], v[1], v[2]); });
    }
    return d;
}

}  // namespace glint::suite::loader
