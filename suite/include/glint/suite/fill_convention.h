// Run-time detection of a backend's fill convention, after piglit's triangle-rasterization test
// (mesa3d/piglit:tests/general/triangle-rasterization.cpp): tiny triangles are drawn around one
// pixel centre, each with exactly one edge through that centre, and the pixel tells whether that
// edge owns the centre.
//
// Edges are named in GL's window frame (y up): a "top" edge has the triangle below it, a "left"
// edge has the triangle to its right. Only axis-aligned edges are probed; the conventions in
// policy.h are defined by them (a sloped edge is "left" or "right" by the side its interior lies).
#pragma once

#include "glint/reference/policy.h"
#include "glint/suite/backend.h"

#include <optional>
#include <string>

namespace glint::suite {

struct FillConventionProbe {
    // Whether a pixel centre exactly on an edge of this kind is covered. Each is probed with a
    // counter-clockwise and a clockwise triangle; the flag is set only when both agree.
    bool top = false, left = false, bottom = false, right = false;
    bool windingIndependent = true;  // false: the two windings disagreed for some edge
    std::optional<FillConvention> convention;  // when the four flags form one of policy.h's rules
    std::string renderer;
    [[nodiscard]] std::string describe() const;
};

// Draws eight one-triangle scenes (four edges × two windings) on `backend`, 8×8 pixels, lighting
// and depth test off; throws what Backend::render throws.
[[nodiscard]] FillConventionProbe detectFillConvention(Backend& backend);

}  // namespace glint::suite
