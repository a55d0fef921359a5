// A progress line on stderr, `[37/99] spot/cutoff_30`, shown on a terminal and erased before each
// line of output is printed. In a pipe or a CI log it shows nothing, or, for a long command that
// prints only at its end (glint bench), one plain line per step (Logged::yes).
#pragma once

#include <fmt/format.h>

#include <cstddef>
#include <string>
#include <utility>
#include <unistd.h>

namespace glint::cli {

class Progress {
public:
    enum class Logged { no, yes };
    explicit Progress(std::size_t total, Logged logged = Logged::no, std::string prefix = "")
        : total_(total), tty_(::isatty(STDERR_FILENO) == 1 && total > 1), logged_(logged == Logged::yes),
          prefix_(std::move(prefix)) {}
    void show(std::size_t i, const std::string& key) {
        if (tty_) fmt::print(stderr, "\r\033[K{}[{}/{}] {}", prefix_, i + 1, total_, key);
        else if (logged_) fmt::print(stderr, "{}[{}/{}] {}\n", prefix_, i + 1, total_, key);
    }
    void clear() {
        if (tty_) fmt::print(stderr, "\r\033[K");
    }

private:
    std::size_t total_;
    bool tty_, logged_;
    std::string prefix_;
};

}  // namespace glint::cli
