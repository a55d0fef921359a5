// [light_model] (glLightModel) and [[light]] (glLight, GL_LIGHT0..GL_LIGHT7).
#include "parser.h"

namespace glint::suite::loader {

void Parser::lightModel(const Table& t, LightModel& lm) const {
    checkKeys(t, {"ambient", "local_viewer", "two_side", "color_control"}, "[light_model]");
    if (const auto* n = t["ambient"]) collect([&] { lm.ambient = color(*n, t.at("ambient")); });
    if (const auto* n = t["local_viewer"]) collect([&] { lm.localViewer = boolean(*n, t.at("local_viewer")); });
    if (const auto* n = t["two_side"]) collect([&] { lm.twoSide = boolean(*n, t.at("two_side")); });
    if (const auto* n = t["color_control"])
        collect([&] {
            lm.colorControl = choice<ColorControl>(
                *n, t.at("color_control"),
                {{"single", ColorControl::single}, {"separate_specular", ColorControl::separateSpecular}});
        });
}

// `objectCount` is 0 when the scene's `object` is not an array of tables (objectCountUnknown_).
LightDesc Parser::light(const Table& t, int index, std::size_t objectCount) const {
    const bool known = checkKeys(t,
              {"position", "space", "object", "ambient", "diffuse", "specular", "spot_direction", "spot_exponent", "spot_cutoff",
               "attenuation"},
              "[[light]]");
    LightDesc d;
    d.light = Light::defaults(index);
    Light& l = d.light;
    if (const auto* n = t["position"])
        collect([&] {
            const std::string key = t.at("position");
            const auto v = reals(*n, key, 4, 4, "[x, y, z, w]");
            d.position = {v[0], v[1], v[2], v[3]};
            // A directional light is its direction: (0, 0, 0, 0) has none, and VP would be 0/0.
            if (v[3] == 0 && v[0] == 0 && v[1] == 0 && v[2] == 0)
                fail(*n, key, "expected a non-zero direction for a directional light (w = 0), got [0, 0, 0, 0]");
        });
    bool spaceRead = true;
    if (const auto* n = t["space"])
        spaceRead = collect([&] {
            d.space = choice<LightSpace>(*n, t.at("space"),
                                         {{"eye", LightSpace::eye}, {"world", LightSpace::world}, {"object", LightSpace::object}});
        });
    // space = "object": specified under view × that object's transforms, so it moves with it.
    // Whether `object` belongs here depends on `space`: not judged when `space` failed to read.
    if (const auto* n = t["object"]; n && spaceRead) {
        collect([&] {
            const std::string key = t.at("object");
            if (d.space != LightSpace::object) fail(*n, key, "expected `object` only with space = \"object\"");
            const std::int64_t i = integer(*n, key);
            if (objectCountUnknown_) return;  // no count to check it against (recorded at `object`)
            if (i < 0 || std::uint64_t(i) >= objectCount)
                fail(*n, key, fmt::format("expected the index of one of the scene's {} [[object]]s (from 0), got {}",
                                          objectCount, i));
            d.object = std::size_t(i);
        });
    } else if (!n && d.space == LightSpace::object && known) {
        record(t.t.source(), t.path, "expected `object`, the index of the [[object]] the light is attached to, got none");
    }
    if (const auto* n = t["ambient"]) collect([&] { l.ambient = color(*n, t.at("ambient")); });
    if (const auto* n = t["diffuse"]) collect([&] { l.diffuse = color(*n, t.at("diffuse")); });
    if (const auto* n = t["specular"]) collect([&] { l.specular = color(*n, t.at("specular")); });
    // The spot direction is normalized by the lighting equation: a zero vector has no direction.
    if (const auto* n = t["spot_direction"]) collect([&] { d.spotDirection = nonZeroVec3(*n, t.at("spot_direction")); });
    if (const auto* n = t["spot_exponent"])
        collect([&] { l.spotExponent = exponent(*n, t.at("spot_exponent"), "GL_SPOT_EXPONENT"); });
    if (const auto* n = t["spot_cutoff"])
        collect([&] {
            const std::string key = t.at("spot_cutoff");
            const double v = real(*n, key);
            if (!((v >= 0 && v <= 90) || v == 180))
                fail(*n, key, fmt::format("expected GL_SPOT_CUTOFF in [0, 90] or exactly 180, got {}", number(v)));
            l.spotCutoff = checked(*n, key, [&] { return SpotCutoff(v); });
        });
    if (const auto* n = t["attenuation"])
        collect([&] {
            const std::string key = t.at("attenuation");
            const auto v = reals(*n, key, 3, 3, "[constant, linear, quadratic]");
            const toml::array& a = *n->as_array();
            bool ok = true;
            for (std::size_t i = 0; i < 3; ++i)
                if (!(v[i] >= 0)) {
                    record(a[i].source(), indexed(key, i),
                           fmt::format("expected an attenuation coefficient ≥ 0, got {}", number(v[i])));
                    ok = false;
                }
            if (ok) l.attenuation = checked(*n, key, [&] { return Attenuation(v[0], v[1], v[2]); });
        });
    return d;
}

}  // namespace glint::suite::loader
