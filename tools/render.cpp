// glint render SCENE: one scene through the reference or a GL backend, written as EXR or PNG.
#include "commands.h"

#include "glint/reference/geometry.h"
#include "glint/reference/render.h"
#include "glint/suite/backend.h"
#include "glint/suite/image_io.h"
#include "glint/suite/scene_loader.h"

#include <fmt/format.h>

#include <memory>

namespace glint::cli {
namespace {

struct RenderArgs {
    std::string scene, output, backend = "reference", policy;
    int threads = 0;
    suite::SceneBudget budget;
};

int runRender(const RenderArgs& args) {
    SceneDesc scene;
    try {
        scene = suite::loadScene(args.scene, args.budget);
    } catch (const suite::SceneError& e) {
        fmt::print(stderr, "{}\n", e.what());
        return kInputError;
    }
    Image image;
    if (args.backend == "reference") {
        const std::string policyName = args.policy.empty() ? "spec" : args.policy;
        const auto policy = Policy::profile(policyName);
        if (!policy) {
            fmt::print(stderr, "glint render: --policy: unknown profile '{}'\n", policyName);
            return kInputError;
        }
        image = render(scene, *policy, RenderOptions{args.threads}).color;
    } else {
        try {
            auto backend = suite::makeBackend(args.backend);
            image = backend->render(scene, expandScene(scene)).color;
        } catch (const suite::BackendUnavailable& e) {
            fmt::print(stderr, "glint render: backend unavailable: {}\n", e.what());
            return kBackendUnavailable;
        }
    }
    suite::writeImage(image, args.output);
    return kPass;
}

}  // namespace

void addRenderCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<RenderArgs>();
    CLI::App* cmd = app.add_subcommand("render", "Render one scene to an image");
    cmd->add_option("SCENE", args->scene, "scene file (.toml)")->required();
    cmd->add_option("-o,--output", args->output, "output image: .exr (float) or .png (8-bit)")->required();
    cmd->add_option("--backend", args->backend, "reference | osmesa | osmesa-softpipe | egl | …")
        ->check(CLI::IsMember([] { auto n = suite::backendNames(); n.insert(n.begin(), "reference"); return n; }()));
    cmd->add_option("--policy", args->policy, "reference policy profile: spec | mesa-llvmpipe | mesa-softpipe");
    cmd->add_option("--threads", args->threads, "reference render threads (0: all cores; at most 64, larger counts use 64)")->check(CLI::NonNegativeNumber);
    cmd->add_option("--max-primitives", args->budget.maxPrimitives, "the scene-wide budget: triangles and points all objects together may draw (default 4194304)")->check(CLI::PositiveNumber);
    cmd->callback([args, &exitCode] { exitCode = runRender(*args); });
}

}  // namespace glint::cli
