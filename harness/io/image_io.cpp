// SPDX-License-Identifier: MIT
// OpenImageIO-backed image reading and writing.
#include "harness/io/image_io.h"

#include <algorithm>
#include <cmath>

#if SLR_WITH_OPENIMAGEIO
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>
#endif

#include "harness/errors.h"

namespace slr {

double LinearToSrgb(double v) {
    v = std::clamp(v, 0.0, 1.0);
    return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
}

RgbImage ToRgb(const Image& image) {
    RgbImage out;
    out.width = image.width;
    out.height = image.height;
    out.rgb.assign(image.rgb.begin(), image.rgb.end());
    return out;
}

#if SLR_WITH_OPENIMAGEIO

namespace {

std::string Extension(const std::string& path) {
    const auto dot = path.find_last_of('.');
    std::string ext = dot == std::string::npos ? "" : path.substr(dot);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

void Write(const OIIO::ImageSpec& spec, const void* pixels, OIIO::TypeDesc pixelType, const std::string& path) {
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw InputError(path + ": cannot create an image writer: " + OIIO::geterror());
    if (!out->open(path, spec)) throw InputError(path + ": cannot open for writing: " + out->geterror());
    if (!out->write_image(pixelType, pixels)) throw InputError(path + ": write failed: " + out->geterror());
    if (!out->close()) throw InputError(path + ": close failed: " + out->geterror());
}

}  // namespace

void WriteRgbImage(const RgbImage& image, const std::string& path, PngEncoding encoding) {
    const std::string ext = Extension(path);
    if (ext == ".png") {
        std::vector<std::uint16_t> px(image.rgb.size());
        for (std::size_t i = 0; i < px.size(); ++i) {
            double v = std::clamp(double(image.rgb[i]), 0.0, 1.0);
            if (encoding == PngEncoding::kSrgb) v = LinearToSrgb(v);
            px[i] = std::uint16_t(std::floor(v * 65535 + 0.5));  // POV-Ray's IntEncode rounding
        }
        OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT16);
        spec.attribute("oiio:ColorSpace", encoding == PngEncoding::kSrgb ? "sRGB" : "linear");
        if (encoding == PngEncoding::kLinear) spec.attribute("oiio:Gamma", 1.0f);
        Write(spec, px.data(), OIIO::TypeDesc::UINT16, path);
    } else if (ext == ".exr") {
        OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::FLOAT);
        Write(spec, image.rgb.data(), OIIO::TypeDesc::FLOAT, path);
    } else {
        throw InputError(path + ": unknown image format (expected .png or .exr)");
    }
}

void WritePreviewPng(const RgbImage& image, const std::string& path, bool fromLinear) {
    std::vector<std::uint8_t> px(image.rgb.size());
    for (std::size_t i = 0; i < px.size(); ++i) {
        double v = std::clamp(double(image.rgb[i]), 0.0, 1.0);
        if (fromLinear) v = LinearToSrgb(v);
        px[i] = std::uint8_t(std::floor(v * 255 + 0.5));
    }
    OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    spec.attribute("png:compressionLevel", 9);  // the report keeps hundreds of these
    Write(spec, px.data(), OIIO::TypeDesc::UINT8, path);
}

void WriteImage(const Image& image, const std::string& path, PngEncoding encoding) {
    const std::string ext = Extension(path);
    if (ext == ".png") {
        WriteRgbImage(ToRgb(image), path, encoding);
    } else if (ext == ".exr") {
        const std::size_t n = std::size_t(image.width) * image.height;
        std::vector<float> px(n * 5);
        for (std::size_t i = 0; i < n; ++i) {
            for (int c = 0; c < 3; ++c) px[5 * i + c] = float(image.rgb[3 * i + c]);
            px[5 * i + 3] = image.triangle[i] != kNoTriangle ? 1.0f : 0.0f;
            px[5 * i + 4] = float(image.depth[i]);
        }
        OIIO::ImageSpec spec(image.width, image.height, 5, OIIO::TypeDesc::FLOAT);
        spec.channelnames = {"R", "G", "B", "A", "Z"};
        spec.alpha_channel = 3;
        spec.z_channel = 4;
        Write(spec, px.data(), OIIO::TypeDesc::FLOAT, path);
    } else {
        throw InputError(path + ": unknown image format (expected .png or .exr)");
    }
}

RgbImage ReadRgbImage(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) throw InputError(path + ": cannot read the image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.nchannels < 3) throw InputError(path + ": expected at least 3 channels (RGB)");
    RgbImage img;
    img.width = spec.width;
    img.height = spec.height;
    img.rgb.resize(std::size_t(spec.width) * spec.height * 3);
    if (!in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, img.rgb.data()))
        throw InputError(path + ": cannot read the pixels: " + in->geterror());
    in->close();
    return img;
}

#else

// A build without OpenImageIO (SLR_WITH_OPENIMAGEIO=OFF, the AArch64 cross build) renders,
// checks and fuzzes, but reads and writes no image file.
namespace {
[[noreturn]] void NoImageFiles(const std::string& path) {
    throw InputError(path + ": this build of slr has no OpenImageIO (SLR_WITH_OPENIMAGEIO=OFF), so no image files");
}
}  // namespace

void WriteRgbImage(const RgbImage&, const std::string& path, PngEncoding) { NoImageFiles(path); }
void WritePreviewPng(const RgbImage&, const std::string& path, bool) { NoImageFiles(path); }
void WriteImage(const Image&, const std::string& path, PngEncoding) { NoImageFiles(path); }
RgbImage ReadRgbImage(const std::string& path) { NoImageFiles(path); }

#endif

}  // namespace slr
