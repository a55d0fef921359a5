// softpipe's set-up and evaluation of an attribute plane, in float, operation by operation as Mesa
// 22.3.6 writes them: sp_setup.c (setup_sort_vertices, tri_linear_coeff; tri_persp_coeff is the
// same on the premultiplied values) and tgsi_exec.c (eval_linear_coef, eval_perspective_coef: the
// quad's corner, then + dadx, + dady for its other pixels). Plain C on x86-64: no fused
// multiply-add. Shared by the reference's rounding-bound test (plane_rounding_test.cpp) and the
// suite's check of it against the real driver (suite/tests/softpipe_rows_test.cpp).
#pragma once

#include <algorithm>
#include <array>

namespace glint::test {

// A vertex in softpipe's own window coordinates (its y the driver's: policy.h, WindowRows).
struct SoftpipeVertex {
    float x, y;
};

// A plane as tri_linear_coeff leaves it: a0 at the window origin, the gradients.
struct SoftpipePlane {
    float a0, dadx, dady;
    // Its value at pixel (px, py) of softpipe's window: the quad's corner (even x and y), then the
    // pixel's offsets within the quad; without `quadOffsets` every pixel takes its corner's value
    // (a negative control).
    [[nodiscard]] float at(int px, int py, bool quadOffsets = true) const {
        const bool right = (px & 1) && quadOffsets, up = (py & 1) && quadOffsets;
        const float qx = float(px & ~1), qy = float(py & ~1);
        const float a = a0 + dadx * qx + dady * qy;
        if (right && up) return a + dadx + dady;
        if (right) return a + dadx;
        if (up) return a + dady;
        return a;
    }
};

// setup_sort_vertices and the edges' deltas: vmin, vmid, vmax by y.
class SoftpipeSetup {
public:
    explicit SoftpipeSetup(const std::array<SoftpipeVertex, 3>& v) : order_{0, 1, 2} {
        std::sort(order_.begin(), order_.end(), [&](int a, int b) { return v[std::size_t(a)].y < v[std::size_t(b)].y; });
        vmin_ = v[std::size_t(order_[0])];
        const SoftpipeVertex &vmid = v[std::size_t(order_[1])], &vmax = v[std::size_t(order_[2])];
        ebotDx_ = vmid.x - vmin_.x;
        ebotDy_ = vmid.y - vmin_.y;
        emajDx_ = vmax.x - vmin_.x;
        emajDy_ = vmax.y - vmin_.y;
        const float area = emajDx_ * ebotDy_ - ebotDx_ * emajDy_;
        oneOverArea_ = 1.0f / area;
    }
    // tri_linear_coeff of the values at the vertices (in the order given to the constructor);
    // `pixelOffset` 0.5 as GL's half-pixel centres make it (0: a negative control).
    [[nodiscard]] SoftpipePlane plane(const std::array<float, 3>& value, float pixelOffset = 0.5f) const {
        const float v0 = value[std::size_t(order_[0])], v1 = value[std::size_t(order_[1])],
                    v2 = value[std::size_t(order_[2])];
        const float botda = v1 - v0, majda = v2 - v0;
        const float a = ebotDy_ * majda - botda * emajDy_;
        const float b = emajDx_ * botda - majda * ebotDx_;
        const float dadx = a * oneOverArea_, dady = b * oneOverArea_;
        return {v0 - (dadx * (vmin_.x - pixelOffset) + dady * (vmin_.y - pixelOffset)), dadx, dady};
    }

private:
    std::array<int, 3> order_;
    SoftpipeVertex vmin_{};
    float ebotDx_ = 0, ebotDy_ = 0, emajDx_ = 0, emajDy_ = 0, oneOverArea_ = 0;
};

}  // namespace glint::test
