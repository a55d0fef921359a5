// A progress line on stderr, `[37/99] spot/cutoff_30`, shown only on a terminal (never in a pipe
// or a CI log) and erased before each line of output is printed.
#pragma once

#include <fmt/format.h>

#include <cstddef>
#include <string>
#include <unistd.h>

namespace glint::cli {

class Progress {
public:
    explicit Progress(std::size_t total) : total_(total), tty_(::isatty(STDERR_FILENO) == 1 && total > 1) {}
    void show(std::size_t i, const std::string& key) {
        if (tty_) fmt::print(stderr, "\r\033[K[{}/{}] {}", i + 1, total_, key);
    }
    void clear() {
        if (tty_) fmt::print(stderr, "\r\033[K");
    }

private:
    std::size_t total_;
    bool tty_;
};

}  // namespace glint::cli
