#include "glint/suite/detail/imageio_module.h"
#include "glint/suite/detail/temporary_file.h"
#include "glint/suite/image_io.h"

#include <OpenImageIO/imageio.h>

#include <OpenImageIO/filesystem.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <unistd.h>

namespace glint::suite::oiio {
namespace fs = std::filesystem;

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

void writeImageOrThrow(const Image& image, const std::string& path) {
    const bool png = endsWith(path, ".png");
    if (!png && !endsWith(path, ".exr"))
        throw ImageError(fmt::format("{}: expected an output name ending in .exr or .png", path));
    // The temporary keeps the real extension last so OpenImageIO picks the right writer; it is
    // created exclusively (never through a planted link) and written only through its descriptor,
    // which OpenImageIO reaches through an IOProxy (EXR and PNG writers support one in 2.4).
    const fs::path target(path);
    detail::TemporaryFile tmp;
    try {
        tmp = detail::createTemporaryBeside(target);
    } catch (const std::runtime_error& e) {
        throw ImageError(e.what());
    }
    std::FILE* file = ::fdopen(tmp.fd, "wb");
    if (!file) {
        ::close(tmp.fd);
        ::unlink(tmp.path.c_str());
        throw ImageError(fmt::format("{}: cannot open the temporary {}", path, tmp.path.string()));
    }
    std::string error;
    {
        OIIO::Filesystem::IOFile proxy(file, OIIO::Filesystem::IOProxy::Write);
        auto out = OIIO::ImageOutput::create(tmp.path.string());
        if (!out) {
            error = fmt::format("no writer: {}", OIIO::geterror());
        } else if (!out->supports("ioproxy")) {
            error = "the image writer cannot write through a descriptor (no IOProxy support)";
        } else {
            OIIO::ImageSpec spec(image.width, image.height, 4, png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
            if (!png) spec.attribute("compression", "zip");
            if (!out->set_ioproxy(&proxy) || !out->open(tmp.path.string(), spec)) {
                error = out->geterror();
            } else {
                // Pass the bottom row first with a negative y stride: the file is written top-down.
                const auto rowBytes = static_cast<OIIO::stride_t>(sizeof(glm::vec4)) * image.width;
                const auto* lastRow = reinterpret_cast<const float*>(
                    image.pixels.data() + std::size_t(image.height - 1) * std::size_t(image.width));
                const bool ok = out->write_image(OIIO::TypeDesc::FLOAT, lastRow, OIIO::AutoStride, -rowBytes);
                const bool closed = out->close();
                if (!ok || !closed) error = out->geterror();
            }
        }
    }
    const bool flushed = std::fclose(file) == 0;
    if (error.empty() && !flushed) error = fmt::format("write failed: {}", std::strerror(errno));
    if (!error.empty()) {
        ::unlink(tmp.path.c_str());
        throw ImageError(fmt::format("{}: {}", path, error));
    }
    try {
        detail::renameIntoPlace(tmp.path, target);
    } catch (const std::runtime_error& e) {
        throw ImageError(e.what());
    }
}

Image readImageOrThrow(const std::string& path, int* channels) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw ImageError(fmt::format("{}: no such file", path));
    if (fs::is_directory(path, ec)) throw ImageError(fmt::format("{}: is a directory, expected an image", path));
    auto in = OIIO::ImageInput::open(path);
    if (!in) throw ImageError(fmt::format("{}: not a readable image: {}", path, OIIO::geterror()));
    const OIIO::ImageSpec& spec = in->spec();
    // The size comes from the header, before any pixel is read: a file of a few bytes may claim
    // 20000 × 20000, so the limit is applied before allocating (kMaxImagePixels, image_io.h).
    if (spec.width < 1 || spec.height < 1 || std::int64_t(spec.width) * std::int64_t(spec.height) > kMaxImagePixels)
        throw ImageError(fmt::format("{}: expected an image of 1 to {} pixels (glint's image limit), its header says {}x{}",
                                     path, kMaxImagePixels, spec.width, spec.height));
    if (spec.nchannels != 3 && spec.nchannels != 4)
        throw ImageError(fmt::format("{}: expected 3 or 4 channels (RGB or RGBA), got {}", path, spec.nchannels));
    if (channels) *channels = spec.nchannels;
    Image image;
    image.width = spec.width;
    image.height = spec.height;
    std::vector<float> data(std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(spec.nchannels));
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, data.data()))
        throw ImageError(fmt::format("{}: truncated or corrupt: {}", path, in->geterror()));
    image.pixels.resize(std::size_t(spec.width) * std::size_t(spec.height));
    for (int y = 0; y < spec.height; ++y) {
        for (int x = 0; x < spec.width; ++x) {
            const float* p = &data[(std::size_t(spec.height - 1 - y) * std::size_t(spec.width) + std::size_t(x)) * std::size_t(spec.nchannels)];
            image.at(x, y) = glm::vec4(p[0], p[1], p[2], spec.nchannels == 4 ? p[3] : 1.0f);
        }
    }
    return image;
}

// The module's entry points: the functions above, with their errors turned into strings.
bool writeImage(const Image& image, const std::string& path, std::string& error) {
    try {
        writeImageOrThrow(image, path);
        return true;
    } catch (const std::exception& e) {
        error = e.what();
        return false;
    }
}

bool readImage(const std::string& path, Image& image, int& channels, std::string& error) {
    try {
        image = readImageOrThrow(path, &channels);
        return true;
    } catch (const std::exception& e) {
        error = e.what();
        return false;
    }
}

DiffStats diffImages(const Image& a, const Image& b, double threshold);
Image heatmap(const Image& a, const Image& b, double tolerance);

}  // namespace glint::suite::oiio

extern "C" const glint::suite::detail::ImageIoModule* glint_imageio_module() {
    namespace o = glint::suite::oiio;
    // OpenImageIO works on glint's images (at most a few megapixels) with no thread pools of its
    // own: the work is small, the result does not depend on scheduling, and worker threads that
    // outlive a test process made LeakSanitizer's exit-time scan crash (asan preset).
    static const bool singleThreaded = [] {
        OIIO::attribute("threads", 1);
        OIIO::attribute("exr_threads", -1);  // -1: OpenEXR without its worker pool (0 would mean one per core)
        return true;
    }();
    (void)singleThreaded;
    static const glint::suite::detail::ImageIoModule module{
        glint::suite::detail::kImageIoAbiVersion, &o::writeImage, &o::readImage, &o::diffImages, &o::heatmap};
    return &module;
}
