// The parser's message helpers: near-miss suggestions and the "got ..." half of a message.
#include "parser.h"

namespace glint::suite::loader {

std::size_t editDistance(std::string_view a, std::string_view b) {
    // Three rows of the table, not the whole of it: a 1 MB key costs 1 MB per row, not a million
    // row allocations.
    const std::size_t m = b.size();
    std::vector<std::size_t> prev2(m + 1), prev(m + 1), cur(m + 1);
    for (std::size_t j = 0; j <= m; ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (std::size_t j = 1; j <= m; ++j) {
            const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) cur[j] = std::min(cur[j], prev2[j - 2] + 1);
        }
        std::swap(prev2, prev);
        std::swap(prev, cur);
    }
    return prev[m];
}

std::string_view nearest(std::string_view word, Keys candidates) {
    std::string_view best;
    std::size_t bestDistance = 3;
    for (std::string_view c : candidates) {
        // The distance is at least the difference in length: no need to compute it beyond that.
        if ((word.size() > c.size() ? word.size() - c.size() : c.size() - word.size()) >= bestDistance) continue;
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
            return fmt::format("string \"{}\"", escapeForTerminal(n.as_string()->get(), 40));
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
