// [camera]: the projection (glOrtho, glFrustum, gluPerspective) and gluLookAt.
#include "parser.h"

namespace glint::suite::loader {

void Parser::camera(const Table& t, Camera& cam) const {
    checkKeys(t, {"ortho", "frustum", "perspective", "eye", "center", "up"}, "[camera]");
    const toml::node* projection = nullptr;
    std::string projectionKey;
    for (std::string_view k : {"ortho", "frustum", "perspective"}) {
        const toml::node* n = t[k];
        if (!n) continue;
        if (projection) {
            // Which of the two the file means is unknown: neither is read.
            const toml::node* later = before(n->source().begin, projection->source().begin) ? projection : n;
            record(later->source(), t.at(later == n ? k : projectionKey),
                   fmt::format("expected one projection (ortho, frustum or perspective), got both `{}` and `{}`",
                               projectionKey, k));
            projection = nullptr;
            break;
        }
        projection = n;
        projectionKey = std::string(k);
    }
    // Once the parameters are read, each of their conditions is its own error.
    const auto check = [&](bool ok, const toml::node& n, const std::string& key, const std::string& message) {
        if (!ok) record(n.source(), key, message);
    };
    if (projection) collect([&] {
        const std::string key = t.at(projectionKey);
        if (projectionKey == "perspective") {
            // gluPerspective(fovy, aspect, n, f): fovy strictly inside (0, 180) or cot(fovy/2) is
            // infinite or zero; n, f as glFrustum.
            const auto v = reals(*projection, key, 3, 3, "[fovy, near, far]");
            const toml::array& a = *projection->as_array();
            check(v[0] > 0 && v[0] < 180, a[0], indexed(key, 0), fmt::format("expected fovy in (0, 180) degrees, got {}", number(v[0])));
            check(v[1] > 0, a[1], indexed(key, 1), fmt::format("expected near > 0, got {}", number(v[1])));
            check(v[2] > 0, a[2], indexed(key, 2), fmt::format("expected far > 0, got {}", number(v[2])));
            check(v[1] != v[2], a[2], indexed(key, 2), fmt::format("expected far ≠ near, got both {}", number(v[1])));
            cam.projection = Camera::Projection::perspective;
            cam.params = {v[0], v[1], v[2], 0, 0, 0};
        } else {
            // glOrtho / glFrustum: INVALID_VALUE when l = r, b = t or n = f; glFrustum also when
            // n ≤ 0 or f ≤ 0 (GL 2.1 §2.11.1).
            const bool frustum = projectionKey == "frustum";
            const auto v = reals(*projection, key, 6, 6, "[left, right, bottom, top, near, far]");
            const toml::array& a = *projection->as_array();
            check(v[0] != v[1], a[1], indexed(key, 1), fmt::format("expected right ≠ left, got both {}", number(v[0])));
            check(v[2] != v[3], a[3], indexed(key, 3), fmt::format("expected top ≠ bottom, got both {}", number(v[2])));
            check(!frustum || v[4] > 0, a[4], indexed(key, 4), fmt::format("expected near > 0, got {}", number(v[4])));
            check(!frustum || v[5] > 0, a[5], indexed(key, 5), fmt::format("expected far > 0, got {}", number(v[5])));
            check(v[4] != v[5], a[5], indexed(key, 5), fmt::format("expected far ≠ near, got both {}", number(v[4])));
            cam.projection = frustum ? Camera::Projection::frustum : Camera::Projection::ortho;
            std::copy(v.begin(), v.end(), cam.params.begin());
        }
    });
    const toml::node* eye = t["eye"];
    const toml::node* center = t["center"];
    const toml::node* up = t["up"];
    bool frameRead = true;
    if (eye) frameRead &= collect([&] { cam.eye = vec3(*eye, t.at("eye")); });
    if (center) frameRead &= collect([&] { cam.center = vec3(*center, t.at("center")); });
    if (up) frameRead &= collect([&] { cam.up = vec3(*up, t.at("up")); });
    // The frame's checks need all three points as the file means them: not checked (and so not
    // blamed on the defaults) when one of them failed to read.
    if ((eye || center || up) && frameRead) {
        cam.lookAt = true;
        // gluLookAt normalizes center − eye and up × forward: both must be non-zero.
        const glm::dvec3 forward = cam.center - cam.eye;
        if (forward == glm::dvec3(0.0))
            fail(center ? *center : *eye, t.at(center ? "center" : "eye"), "expected center ≠ eye, got the same point");
        const double sine = glm::length(glm::cross(forward, cam.up)) / (glm::length(forward) * glm::length(cam.up));
        if (!(sine > 1e-9) && up)
            fail(*up, t.at("up"),
                 "expected `up` not parallel to center − eye (gluLookAt has no frame), got a parallel or zero vector");
        // No `up` in the file: the default (0, 1, 0) is parallel to the direction eye and center give.
        if (!(sine > 1e-9))
            fail(center ? *center : *eye, t.at(center ? "center" : "eye"),
                 "expected center − eye not parallel to the default up (0, 1, 0) (gluLookAt has no frame), got a "
                 "parallel direction; give an `up`");
    }
}

}  // namespace glint::suite::loader
