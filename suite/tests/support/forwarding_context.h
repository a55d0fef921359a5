// A GL context that forwards everything to another one, with its own copy of the entry points:
// the base of the tests' decorators, which replace some entry points in api_ (a GL error or a
// wrong draw injected on request) and leave the rest to the driver.
#pragma once

#include "glint/suite/gl_context.h"

#include <memory>
#include <string>
#include <utility>

namespace glint::test {

class ForwardingContext : public suite::GlContext {
public:
    explicit ForwardingContext(std::unique_ptr<suite::GlContext> inner) : inner_(std::move(inner)), api_(inner_->api()) {}
    [[nodiscard]] const suite::GlApi& api() const override { return api_; }
    void bindFramebuffer(int width, int height, bool rgba8) override { inner_->bindFramebuffer(width, height, rgba8); }
    void readColor(Image& into) override { inner_->readColor(into); }
    [[nodiscard]] std::string name() const override { return inner_->name(); }
    [[nodiscard]] std::string renderer() const override { return inner_->renderer(); }
    [[nodiscard]] std::string version() const override { return inner_->version(); }

protected:
    std::unique_ptr<suite::GlContext> inner_;
    suite::GlApi api_;  // the driver's entry points, some replaced by the decorator
};

}  // namespace glint::test
