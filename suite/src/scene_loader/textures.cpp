// An [[object]]'s `texture` table (one 2-D RGBA8 texture, GL_NEAREST) and its `texcoords`: the
// image inline (`texels`) or a procedural checker (`checker` and `cells`), the wrap modes and the
// texture environment. scenes/README.md documents each key.
#include "parser.h"

namespace glint::suite::loader {
namespace {

// A texture coordinate far outside [0, 1] only repeats or clamps; the bound keeps floor(s·w) of
// every accepted coordinate inside an int (the reference's texel selection).
constexpr double kMaxTexcoord = 1024;
constexpr int kMaxTextureSize = 256;

}  // namespace

std::array<std::uint8_t, 4> Parser::texel(const toml::node& n, const std::string& key) const {
    const std::string what = "an array of 3 or 4 integers [r, g, b] or [r, g, b, a] in [0, 255] (RGBA8)";
    const toml::array& a = array(n, key, what);
    if (a.size() < 3 || a.size() > 4) expected(n, key, what);
    std::array<std::uint8_t, 4> out{0, 0, 0, 255};  // three components: alpha 255, as for a colour
    for (std::size_t i = 0; i < a.size(); ++i) out[i] = std::uint8_t(integerIn(a[i], indexed(key, i), 0, 255));
    return out;
}

void Parser::objectTexture(const Table& t, ObjectDesc& obj, const SceneDesc& scene) const {
    const toml::node* tn = t["texture"];
    const toml::node* cn = t["texcoords"];
    if (!tn) {
        if (cn) fail(*cn, t.at("texcoords"), "expected `texcoords` only with a `texture`, got no `texture`");
        return;
    }
    const std::string tkey = t.at("texture");
    const Table tex{table(*tn, tkey, fmt::format("a table ([{}.texture])", t.path)), tkey};
    checkKeys(tex, {"size", "texels", "checker", "cells", "wrap_s", "wrap_t", "env", "filter"}, "a texture");
    // What the reference textures (texture.h): smooth or Phong triangles, not points, not flat.
    if (scene.shadeModel == ShadeModel::flat)
        fail(*tn, tkey, "expected a texture only with shade_model \"smooth\" or \"phong\", got \"flat\" (flat-shaded "
                        "texturing is not implemented in the reference)");
    if (obj.draw == DrawMode::points || (!obj.surface && obj.primitive == Primitive::points))
        fail(*tn, tkey, "expected a texture on triangles, quads or polygons, got points (textured points are not "
                        "implemented in the reference)");
    if (obj.surface && obj.surface->kind == SurfaceKind::metaballs)
        fail(*tn, tkey, "expected a texture on a parametric surface (sphere, torus, ellipsoid, superquadric), got "
                        "surface \"metaballs\", which has no (u, v) to take texture coordinates from");

    TextureDesc d;
    const toml::node* sn = tex["size"];
    if (!sn) fail(*tn, tkey, "expected `size = [width, height]`, got none");
    {
        const std::string key = tex.at("size");
        const std::string what = fmt::format("an array of 2 integers [width, height] in [1, {}]", kMaxTextureSize);
        const toml::array& a = array(*sn, key, what);
        if (a.size() != 2) expected(*sn, key, what);
        d.width = integerIn(a[0], indexed(key, 0), 1, kMaxTextureSize);
        d.height = integerIn(a[1], indexed(key, 1), 1, kMaxTextureSize);
    }
    const std::size_t count = std::size_t(d.width) * std::size_t(d.height);
    const toml::node* texels = tex["texels"];
    const toml::node* checker = tex["checker"];
    if (texels && checker) {
        const toml::node* later = before(texels->source().begin, checker->source().begin) ? checker : texels;
        fail(*later, tex.at(later == checker ? "checker" : "texels"),
             "expected either `texels` (the image) or `checker` (two colours), got both");
    }
    if (!texels && !checker) fail(*tn, tkey, "expected `texels` (the image) or `checker` (two colours), got neither");
    if (const auto* c = tex["cells"]; c && !checker)
        fail(*c, tex.at("cells"), "expected `cells` only with `checker`, got it with `texels`");
    if (texels) {
        const std::string key = tex.at("texels");
        const toml::array& a = array(*texels, key, "an array of [r, g, b, a] texels, rows from t = 0 up");
        if (a.size() != count)
            fail(*texels, key, fmt::format("expected {} texels (width {} × height {}), got {}", count, d.width,
                                           d.height, a.size()));
        for (std::size_t i = 0; i < a.size(); ++i) d.texels.push_back(texel(a[i], indexed(key, i)));
    } else {
        const std::string key = tex.at("checker");
        const toml::array& a = array(*checker, key, "an array of 2 colours [[r, g, b, a], [r, g, b, a]] in [0, 255]");
        if (a.size() != 2)
            fail(*checker, key, fmt::format("expected 2 colours (the checker's two), got {}", a.size()));
        const std::array<std::array<std::uint8_t, 4>, 2> colors{texel(a[0], indexed(key, 0)), texel(a[1], indexed(key, 1))};
        const toml::node* cells = tex["cells"];
        if (!cells) fail(*checker, key, "expected `cells = [across, up]` with `checker`, got none");
        const std::string ckey = tex.at("cells");
        const toml::array& ca = array(*cells, ckey, "an array of 2 integers [across, up]");
        if (ca.size() != 2) expected(*cells, ckey, "an array of 2 integers [across, up]");
        const int across = integerIn(ca[0], indexed(ckey, 0), 1, d.width);
        const int up = integerIn(ca[1], indexed(ckey, 1), 1, d.height);
        if (d.width % across != 0)
            fail(ca[0], indexed(ckey, 0), fmt::format("expected a divisor of the width {}, got {}", d.width, across));
        if (d.height % up != 0)
            fail(ca[1], indexed(ckey, 1), fmt::format("expected a divisor of the height {}, got {}", d.height, up));
        // Cell (i / cell width, j / cell height) takes colour 0 where the sum of its indices is even.
        const int cw = d.width / across, ch = d.height / up;
        for (int j = 0; j < d.height; ++j)
            for (int i = 0; i < d.width; ++i) d.texels.push_back(colors[std::size_t((i / cw + j / ch) % 2)]);
    }
    const auto wrap = [&](const char* k) {
        const toml::node* n = tex[k];
        if (!n) return TextureWrap::repeat;
        return choice<TextureWrap>(*n, tex.at(k),
                                   {{"repeat", TextureWrap::repeat}, {"clamp_to_edge", TextureWrap::clampToEdge}});
    };
    d.wrapS = wrap("wrap_s");
    d.wrapT = wrap("wrap_t");
    if (const auto* n = tex["env"])
        d.env = choice<TextureEnv>(*n, tex.at("env"), {{"modulate", TextureEnv::modulate}, {"replace", TextureEnv::replace}});
    if (const auto* n = tex["filter"]) (void)choice<int>(*n, tex.at("filter"), {{"nearest", 0}});

    if (obj.surface) {
        if (cn)
            fail(*cn, t.at("texcoords"), "expected `texcoords` only with explicit `vertices`, got it with a `surface` "
                                         "(a surface's texture coordinates are its own (u, v))");
    } else {
        if (!cn)
            fail(*tn, tkey, fmt::format("expected `texcoords` (one [s, t] per vertex) with a texture on explicit "
                                        "`vertices`, got none"));
        const std::string key = t.at("texcoords");
        const toml::array& a = array(*cn, key, "an array of [s, t] texture coordinates, one per vertex");
        if (a.size() != obj.vertices.size())
            fail(*cn, key, fmt::format("expected {} texture coordinates (one per vertex), got {}", obj.vertices.size(),
                                       a.size()));
        for (std::size_t i = 0; i < a.size(); ++i) {
            const std::string k = indexed(key, i);
            const auto v = reals(a[i], k, 2, 2, "[s, t]");
            const toml::array& st = *a[i].as_array();
            for (std::size_t c = 0; c < 2; ++c)
                if (!(std::abs(v[c]) <= kMaxTexcoord))
                    fail(st[c], indexed(k, c), fmt::format("expected a texture coordinate in [-{0}, {0}], got {1}",
                                                           number(kMaxTexcoord), number(v[c])));
            obj.texcoords.emplace_back(v[0], v[1]);
        }
    }
    obj.texture = std::move(d);
}

}  // namespace glint::suite::loader
