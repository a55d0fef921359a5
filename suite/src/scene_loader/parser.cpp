// The parser's message helpers: near-miss suggestions and the "got ..." half of a message.
#include "parser.h"

namespace glint::suite::loader {

std::size_t editDistance(std::string_view a, std::string_view b) {
    const std::size_t n = a.size(), m = b.size();
    std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
    for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= n; ++i)
        for (std::size_t j = 1; j <= m; ++j) {
            const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[n][m];
}

std::string_view nearest(std::string_view word, Keys candidates) {
    std::string_view best;
    std::size_t bestDistance = 3;
    for (std::string_view c : candidates) {
        const std::size_t dist = editDistance(word, c);
        if (dist < bestDistance) {
            best = c;
            bestDistance = dist;
        }
    }
    return best;
}

std::string quotedList(Keys items, std::string_view quote) {
    std::string out;
    for (std::string_view s : items) {
        if (!out.empty()) out += ", ";
        out += fmt::format("{}{}{}", quote, s, quote);
    }
    return out;
}

std::string number(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return fmt::format("{}", v);
}

std::string describe(const toml::node& n) {
    switch (n.type()) {
        case toml::node_type::string: {
            std::string s(n.as_string()->get());
            if (s.size() > 40) s = s.substr(0, 40) + "...";
            return fmt::format("string \"{}\"", s);
        }
        case toml::node_type::integer: return fmt::format("integer {}", n.as_integer()->get());
        case toml::node_type::floating_point: return "float " + number(n.as_floating_point()->get());
        case toml::node_type::boolean: return n.as_boolean()->get() ? "boolean true" : "boolean false";
        case toml::node_type::array: {
            const std::size_t count = n.as_array()->size();
            return fmt::format("an array of {} element{}", count, count == 1 ? "" : "s");
        }
        case toml::node_type::table: return "a table";
        case toml::node_type::date: return "a date";
        case toml::node_type::time: return "a time";
        case toml::node_type::date_time: return "a date-time";
        case toml::node_type::none: break;
    }
    return "nothing";
}

}  // namespace glint::suite::loader
