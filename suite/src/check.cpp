#include "glint/suite/check.h"

#include "glint/reference/geometry.h"

#include <fmt/format.h>

#include <chrono>

namespace glint::suite {
namespace {

template <class F> double timeMs(F&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

const char* toString(Outcome o) {
    switch (o) {
        case Outcome::pass: return "PASS";
        case Outcome::fail: return "FAIL";
        case Outcome::xfailVerified: return "XFAIL-verified";
        case Outcome::xpass: return "XPASS-stale";
        case Outcome::backendError: return "BACKEND-ERROR";
        case Outcome::xfail: return "XFAIL";
        case Outcome::flake: return "FLAKE";
        case Outcome::skip: return "SKIP";
        case Outcome::crash: return "CRASH";
        case Outcome::timeout: return "TIMEOUT";
    }
    return "?";
}

bool isSuccess(Outcome o) {
    return o != Outcome::fail && o != Outcome::xpass && o != Outcome::backendError && o != Outcome::crash &&
           o != Outcome::timeout;
}

Outcome lostProcessOutcome(Outcome crashOrTimeout, const std::string& expectationKind) {
    if (expectationKind == toString(ExpectationKind::fail)) return Outcome::xfail;
    if (expectationKind == toString(ExpectationKind::flake)) return Outcome::flake;
    return crashOrTimeout;
}

Policy implementationPolicy(const std::string& backend) {
    if (backend == "osmesa-softpipe") return *Policy::profile("mesa-softpipe");
    if (backend == "egl-softpipe") return *Policy::profile("mesa-softpipe-fbo");
    if (backend == "zink-lavapipe" || backend == "zink-swiftshader") return *Policy::profile(backend);
    return *Policy::profile("mesa-llvmpipe");
}

SceneCheck checkScene(const SceneDesc& scene, Backend& backend, const Policy& implementation,
                      const Expectations& expectations) {
    SceneCheck c;
    c.policy = Policy::conformant(implementation);
    c.tolerance = deriveTolerance(scene, c.policy);
    c.expectation = expectations.find(scene, backend.name());
    const ExpectationKind kind = c.expectation ? c.expectation->kind : ExpectationKind::deviation;
    if (c.expectation && kind == ExpectationKind::skip) {
        c.outcome = Outcome::skip;
        return c;
    }
    // What a known failure or flake makes of a failure of this check.
    const auto failed = [&](Outcome otherwise) {
        if (c.expectation && kind == ExpectationKind::fail) return Outcome::xfail;
        if (c.expectation && kind == ExpectationKind::flake) return Outcome::flake;
        return otherwise;
    };
    // Tessellation, transforms and light positions, decided once for every render of this check.
    const ExpandedScene expanded = expandScene(scene);
    c.referenceMs = timeMs([&] { render(scene, expanded, c.policy, {}, c.reference); });
    try {
        c.glMs = timeMs([&] { c.gl = backend.render(scene, expanded); });
    } catch (const BackendError& e) {
        c.outcome = failed(Outcome::backendError);
        c.error = e.what();
        return c;
    } catch (const BackendUnavailable& e) {
        // The backend was created, so it worked once: losing it mid-run (a context refused for
        // this scene) is this scene's failure, and the run goes on with the next one.
        c.outcome = failed(Outcome::backendError);
        c.error = fmt::format("backend unavailable: {}", e.what());
        return c;
    }
    c.result = compare(c.reference, c.gl.color, c.tolerance);
    const bool matches = c.result.verdict == Verdict::pass;
    if (!c.expectation) {
        c.outcome = matches ? Outcome::pass : Outcome::fail;
        return c;
    }
    switch (kind) {
        case ExpectationKind::fail: c.outcome = matches ? Outcome::xpass : Outcome::xfail; return c;
        case ExpectationKind::flake: c.outcome = matches ? Outcome::pass : Outcome::flake; return c;
        case ExpectationKind::skip:
        case ExpectationKind::deviation: break;
    }
    if (matches) {
        c.outcome = Outcome::xpass;
        return c;
    }
    const Policy deviationPolicy = *Policy::profile(c.expectation->policy);
    RefImage modelled;
    render(scene, expanded, deviationPolicy, {}, modelled);
    c.deviationResult = compare(modelled, c.gl.color, deriveTolerance(scene, deviationPolicy));
    c.outcome = c.deviationResult->verdict == Verdict::pass ? Outcome::xfailVerified : Outcome::fail;
    return c;
}

}  // namespace glint::suite
