// The stability catalogue's bookkeeping: every hard case measures its error in float and in double
// against an oracle (long double, an exact rational or a limit derived by hand), checks it against
// its bound, prints one line with both, and adds a row to a table that is written as JSON to
// $GLINT_STABILITY_JSON when the process exits (one array for one run of the executable; under
// ctest each case runs in its own process, so run the executable once to collect them all).
#pragma once

#include "glint/reference/lighting.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace glint::stability {

// Error and bound of one precision; both in the unit the case states (absolute unless it says).
struct Measure {
    double error = 0;
    double bound = 0;
};

// A case that only one precision can run (the renderer lights in float, the rasterizer decides in
// double) leaves the other empty: JSON null, "n/a" in the printed line.
struct Row {
    std::string name;
    std::optional<Measure> f, d;
};

class Table {
public:
    static Table& instance() {
        static Table table;
        return table;
    }
    void add(Row row) { rows_.push_back(std::move(row)); }
    Table(const Table&) = delete;
    Table& operator=(const Table&) = delete;

private:
    Table() = default;
    ~Table() {
        const char* path = std::getenv("GLINT_STABILITY_JSON");
        if (path == nullptr || *path == '\0') return;
        std::FILE* out = std::fopen(path, "w");
        if (out == nullptr) return;
        std::fputs("[\n", out);
        for (std::size_t i = 0; i < rows_.size(); ++i) {
            const Row& r = rows_[i];
            std::fprintf(out, "  {\"case\": \"%s\", \"error_float\": %s, \"bound_float\": %s, "
                              "\"error_double\": %s, \"bound_double\": %s}%s\n",
                         r.name.c_str(), json(r.f, &Measure::error).c_str(), json(r.f, &Measure::bound).c_str(),
                         json(r.d, &Measure::error).c_str(), json(r.d, &Measure::bound).c_str(),
                         i + 1 < rows_.size() ? "," : "");
        }
        std::fputs("]\n", out);
        std::fclose(out);
    }
    static std::string json(const std::optional<Measure>& m, double Measure::*field) {
        if (!m || !std::isfinite((*m).*field)) return "null";
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%.17g", (*m).*field);
        return buffer;
    }
    std::vector<Row> rows_;
};

// Checks both measures against their bounds, prints the line the closing note lists, records it.
// A NaN error fails the check (NaN ≤ bound is false).
inline void record(const std::string& name, std::optional<Measure> f, std::optional<Measure> d) {
    const auto text = [](const std::optional<Measure>& m) {
        if (!m) return std::string("n/a");
        std::ostringstream s;
        s << m->error << " (bound " << m->bound << ")";
        return s.str();
    };
    std::cout << name << ": float error " << text(f) << ", double error " << text(d) << "\n";
    INFO(name << ": float error " << text(f) << ", double error " << text(d));
    if (f) CHECK(f->error <= f->bound);
    if (d) CHECK(d->error <= d->bound);
    Table::instance().add({name, f, d});
}

template <class T> constexpr double eps = double(std::numeric_limits<T>::epsilon());

template <class T> [[nodiscard]] bool finite(const Vec3<T>& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
template <class T> [[nodiscard]] bool finite(const Vec4<T>& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

// max_k |a_k − b_k| with the difference taken in long double; NaN if either side has a NaN.
template <class T> [[nodiscard]] double maxAbsDiff(const Vec3<T>& a, const Vec3<long double>& b) {
    long double m = 0;
    for (int k = 0; k < 3; ++k) {
        const long double d = std::abs(static_cast<long double>(a[k]) - b[k]);
        if (std::isnan(d)) return std::numeric_limits<double>::quiet_NaN();
        m = std::max(m, d);
    }
    return double(m);
}

template <class T> [[nodiscard]] Vec3<long double> wide(const Vec3<T>& v) {
    return Vec3<long double>(v.x, v.y, v.z);
}

// Unit vector in long double, the oracle of every normalization (the inputs are scaled by their
// largest component first so that even long double cannot over- or underflow).
[[nodiscard]] inline Vec3<long double> exactUnit(Vec3<long double> v) {
    const long double m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    if (!(m > 0)) return Vec3<long double>(0);
    v /= m;
    return v / std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
}

// The textbook normalization v/‖v‖ with ‖v‖² formed directly: the naive formula the stable one
// is compared with.
template <class T> [[nodiscard]] Vec3<T> naiveNormalize(const Vec3<T>& v) {
    return v / std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
}

}  // namespace glint::stability
