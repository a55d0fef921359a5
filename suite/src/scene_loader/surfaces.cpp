// An [[object]] with a `surface`: the tessellated shapes (sphere, torus, ellipsoid,
// superquadric, metaballs), each with its own keys, and its normal method.
#include "parser.h"

namespace glint::suite::loader {

SurfaceDesc Parser::surface(const Table& t, ObjectDesc& obj, bool keysKnown) const {
    for (std::string_view k : {"primitive", "normals", "colors"})
        if (const auto* n = t[k])
            record(n->source(), t.at(k), fmt::format("expected `{}` only with explicit `vertices`, got it with a `surface`", k));

    SurfaceDesc s;
    const toml::node& sn = *t["surface"];
    // The kind decides which keys belong and what they mean: an unknown kind ends the surface here
    // (its keys are not judged against a kind the file did not name).
    s.kind = choice<SurfaceKind>(sn, t.at("surface"),
                                 {{"sphere", SurfaceKind::sphere},
                                  {"torus", SurfaceKind::torus},
                                  {"ellipsoid", SurfaceKind::ellipsoid},
                                  {"superquadric", SurfaceKind::superquadric},
                                  {"metaballs", SurfaceKind::metaballs}});
    const std::string kindName(sn.as_string()->get());

    // Each surface admits its own shape keys; another surface's key is an unused parameter.
    static constexpr std::string_view sphereKeys[] = {"radius", "segments"};
    static constexpr std::string_view torusKeys[] = {"major_radius", "minor_radius", "segments"};
    static constexpr std::string_view ellipsoidKeys[] = {"radii", "segments"};
    static constexpr std::string_view superquadricKeys[] = {"radii", "exponents", "segments"};
    static constexpr std::string_view metaballKeys[] = {"balls", "threshold", "grid"};
    std::span<const std::string_view> own;
    switch (s.kind) {
        case SurfaceKind::sphere: own = sphereKeys; break;
        case SurfaceKind::torus: own = torusKeys; break;
        case SurfaceKind::ellipsoid: own = ellipsoidKeys; break;
        case SurfaceKind::superquadric: own = superquadricKeys; break;
        case SurfaceKind::metaballs: own = metaballKeys; break;
    }
    for (std::string_view k : {"radius", "radii", "major_radius", "minor_radius", "exponents", "balls", "threshold",
                               "grid", "segments"})
        if (const auto* n = t[k]; n && std::find(own.begin(), own.end(), k) == own.end())
            record(n->source(), t.at(k),
                   fmt::format("expected a key of surface \"{}\" ({}), got `{}`", kindName, quotedList(own, "`"), k));
    // A key of this surface, present: another surface's key is recorded above and not read.
    const auto mine = [&](std::string_view k) -> const toml::node* {
        return std::find(own.begin(), own.end(), k) == own.end() ? nullptr : t[k];
    };

    bool major = true, minor = true, exponents = true;
    if (const auto* n = mine("radius")) collect([&] { s.radius = positive(*n, t.at("radius")); });
    if (const auto* n = mine("major_radius")) major = collect([&] { s.majorRadius = positive(*n, t.at("major_radius")); });
    if (const auto* n = mine("minor_radius")) minor = collect([&] { s.minorRadius = positive(*n, t.at("minor_radius")); });
    if (const auto* n = mine("radii"))
        collect([&] {
            const std::string key = t.at("radii");
            s.radii = vec3(*n, key);
            const toml::array& a = *n->as_array();
            for (int i = 0; i < 3; ++i)
                if (!(s.radii[i] > 0))
                    record(a[std::size_t(i)].source(), indexed(key, std::size_t(i)),
                           fmt::format("expected a radius > 0, got {}", number(s.radii[i])));
        });
    if (const auto* n = mine("exponents"))
        exponents = collect([&] {
            const std::string key = t.at("exponents");
            const auto v = reals(*n, key, 2, 2, "[e1, e2]");
            const toml::array& a = *n->as_array();
            for (std::size_t i = 0; i < 2; ++i)
                if (!(v[i] > 0)) fail(a[i], indexed(key, i), fmt::format("expected an exponent > 0, got {}", number(v[i])));
            s.exponents = {v[0], v[1]};
        });
    if (const auto* n = mine("segments"))
        collect([&] {
            const std::string key = t.at("segments");
            const toml::array& a = array(*n, key, "an array of 2 integers [u, v]");
            if (a.size() != 2) expected(*n, key, "an array of 2 integers [u, v]");
            for (std::size_t i = 0; i < 2; ++i)
                collect([&] { s.segments[i] = integerIn(a[i], indexed(key, i), kMinSegments, kMaxSegments); });
        });
    if (const auto* n = mine("threshold")) collect([&] { s.threshold = positive(*n, t.at("threshold")); });
    if (const auto* n = mine("grid")) collect([&] { s.gridResolution = integerIn(*n, t.at("grid"), kMinGrid, kMaxGrid); });
    // What the tessellator can build (anything else would throw past the loader): a ring torus,
    // and superquadric exponents below 2, where Barr's surface is still convex enough to have a
    // normal everywhere. Judged only on radii and exponents that were read.
    if (s.kind == SurfaceKind::torus && major && minor && !(s.majorRadius > s.minorRadius)) {
        const toml::node* n = t["minor_radius"] ? t["minor_radius"] : t["major_radius"];
        const std::string key = t.at(t["minor_radius"] ? "minor_radius" : "major_radius");
        const std::string message = fmt::format(
            "expected major_radius > minor_radius (a ring torus; a horn or spindle torus intersects itself), got "
            "major_radius {} and minor_radius {}", number(s.majorRadius), number(s.minorRadius));
        record(n ? n->source() : t.t.source(), n ? key : t.path, message);
    }
    if (s.kind == SurfaceKind::superquadric && t["exponents"] && exponents) {
        const toml::array& a = *t["exponents"]->as_array();
        for (std::size_t i = 0; i < 2; ++i)
            if (!(s.exponents[i] < 2))
                record(a[i].source(), indexed(t.at("exponents"), i),
                       fmt::format("expected an exponent < 2 (the tessellator's range is (0, 2)), got {}", number(s.exponents[i])));
    }
    if (s.kind == SurfaceKind::metaballs) {
        if (const toml::node* bn = t["balls"]; !bn) {
            if (keysKnown) record(t.t.source(), t.path, "expected `balls` for surface \"metaballs\", got none");
        } else {
            collect([&] {
                const std::string key = t.at("balls");
                const toml::array& a = array(*bn, key, "an array of { center = [x, y, z], radius = r } tables");
                if (a.empty()) fail(*bn, key, "expected at least one ball, got an empty array");
                for (std::size_t i = 0; i < a.size(); ++i) collect([&] {
                    const std::string k = indexed(key, i);
                    const Table b{table(a[i], k, "a table { center = [x, y, z], radius = r }"), k};
                    const bool known = checkKeys(b, {"center", "radius"}, "a metaball");
                    Metaball ball;
                    if (const auto* c = b["center"]) collect([&] { ball.center = vec3(*c, b.at("center")); });
                    else if (known) record(a[i].source(), k, "expected `center` in each ball, got none");
                    if (const auto* r = b["radius"]) collect([&] { ball.radius = positive(*r, b.at("radius")); });
                    else if (known) record(a[i].source(), k, "expected `radius` in each ball, got none");
                    s.balls.push_back(ball);
                });
            });
        }
    }

    // Metaballs are implicit only: there is no parametrization to differentiate.
    obj.normalSource = s.kind == SurfaceKind::metaballs ? NormalSource::implicit : NormalSource::parametric;
    if (const auto* n = t["normal"]) collect([&] {
        if (s.kind == SurfaceKind::metaballs)
            obj.normalSource = choice<NormalSource>(*n, t.at("normal"),
                                                    {{"implicit", NormalSource::implicit},
                                                     {"implicit_numeric", NormalSource::implicitNumeric},
                                                     {"face", NormalSource::face},
                                                     {"newell", NormalSource::newell},
                                                     {"smooth", NormalSource::smooth}});
        else
            obj.normalSource = choice<NormalSource>(*n, t.at("normal"),
                                                    {{"parametric", NormalSource::parametric},
                                                     {"parametric_numeric", NormalSource::parametricNumeric},
                                                     {"implicit", NormalSource::implicit},
                                                     {"implicit_numeric", NormalSource::implicitNumeric},
                                                     {"face", NormalSource::face},
                                                     {"newell", NormalSource::newell},
                                                     {"smooth", NormalSource::smooth},
                                                     {"smooth_angle", NormalSource::smoothAngle}});
    });
    return s;
}

}  // namespace glint::suite::loader
