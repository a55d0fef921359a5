// One conformance check: a scene rendered by the reference and by a GL backend, compared within
// its derived tolerance, with the backend's expectations applied. Pure of I/O except for what the
// backend itself does; the CLI and the reports are built from SceneCheck.
#pragma once

#include "glint/reference/policy.h"
#include "glint/reference/render.h"
#include "glint/reference/scene.h"
#include "glint/suite/backend.h"
#include "glint/suite/compare.h"
#include "glint/suite/expectations.h"

#include <optional>
#include <string>

namespace glint::suite {

enum class Outcome {
    pass,           // matches the conformant policy, and no deviation is expected
    fail,           // does not match, and no expectation explains it
    xfailVerified,  // a recorded deviation: fails under the spec, matches under its policy
    xpass,          // a recorded deviation or known failure that no longer reproduces: stale
    backendError,   // the backend failed on this scene (GL error, lost context)
    xfail,          // a known failure ([[fail]]) that fails, or whose backend failed
    flake,          // a known flake ([[flake]]) that fails, or whose backend failed
    skip,           // not run ([[skip]])
    crash,          // the process checking the scene died (glint check's worker: a signal, an exit)
    timeout,        // the process checking the scene gave no result within the run's time limit
};
[[nodiscard]] const char* toString(Outcome o);
// Exit status contribution: pass, xfailVerified, xfail, flake and skip are success.
[[nodiscard]] bool isSuccess(Outcome o);
// What a crash or timeout of the process checking a scene is under the scene's expectation: a
// known failure ([[fail]]) gives XFAIL and a known flake FLAKE, as a backend error does; else itself.
[[nodiscard]] Outcome lostProcessOutcome(Outcome crashOrTimeout, const std::string& expectationKind);

struct SceneCheck {
    Outcome outcome = Outcome::fail;
    Policy policy;                  // the conformant policy the scene was checked against
    PixelTolerance tolerance;
    CompareResult result;           // against `policy`
    std::optional<CompareResult> deviationResult;  // a deviation: against the expectation's policy
    const Expectation* expectation = nullptr;      // the entry that applies to this check, if any
    RefImage reference;             // under `policy`
    GlImage gl;
    std::string error;              // backendError: what the backend said
    double referenceMs = 0, glMs = 0;  // each render alone: the scene is expanded once, before both
};

// `implementation`: the backend's profile (mesa-llvmpipe for osmesa); the scene is checked against
// Policy::conformant(implementation). The scene is expanded (expandScene) once, and that expansion
// is what the reference, the backend and the expectation's policy render. A scene with a [[skip]]
// entry is not rendered at all.
[[nodiscard]] SceneCheck checkScene(const SceneDesc& scene, Backend& backend,
                                    const Policy& implementation, const Expectations& expectations);

// The profile that describes a backend's implementation choices.
[[nodiscard]] Policy implementationPolicy(const std::string& backend);

}  // namespace glint::suite
