// SPDX-License-Identifier: MIT
// Image files: 16-bit PNG written and read back exactly (linear and sRGB), float EXR, the
// clip to [0, 1], a clear error for an unknown extension, and the sRGB transfer function.
#include "harness/io/image_io.h"

#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "harness/errors.h"

namespace slr {
namespace {

std::string TempPath(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("slr-image-io-" + name)).string();
}

Image Ramp(int w, int h, double scale, double offset) {
    Image img(w, h, Vec3(0));
    for (std::size_t k = 0; k < img.rgb.size(); ++k) img.rgb[k] = offset + scale * double(k);
    return img;
}

// The 16-bit code of every channel comes back (as a float within an ulp of code / 65535).
TEST(ImageIo, LinearPngHoldsSixteenBitValuesExactly) {
    const Image img = Ramp(4, 3, 997.0 / 65535, 5.0 / 65535);  // k/65535 for integers k
    const std::string path = TempPath("linear.png");
    WriteImage(img, path);
    const RgbImage back = ReadRgbImage(path);
    ASSERT_EQ(back.width, 4);
    ASSERT_EQ(back.height, 3);
    for (std::size_t k = 0; k < img.rgb.size(); ++k)
        EXPECT_EQ(std::lround(double(back.rgb[k]) * 65535), std::lround(img.rgb[k] * 65535)) << k;
    std::filesystem::remove(path);
}

TEST(ImageIo, PngClipsToTheUnitRange) {
    Image img(2, 1, Vec3(0));
    for (int c = 0; c < 3; ++c) img.rgb[std::size_t(c)] = -0.5, img.rgb[std::size_t(3 + c)] = 7.0;
    const std::string path = TempPath("clip.png");
    WriteImage(img, path);
    const RgbImage back = ReadRgbImage(path);
    EXPECT_EQ(back.At(0, 0, 0), 0.0f);
    EXPECT_EQ(back.At(1, 0, 2), 1.0f);
    std::filesystem::remove(path);
}

TEST(ImageIo, SrgbPngIsTheTransferFunctionOfTheLinearValue) {
    const Image img = Ramp(3, 2, 0.05, 0.01);
    const std::string path = TempPath("srgb.png");
    WriteImage(img, path, PngEncoding::kSrgb);
    const RgbImage back = ReadRgbImage(path);
    for (std::size_t k = 0; k < img.rgb.size(); ++k)
        EXPECT_NEAR(back.rgb[k], LinearToSrgb(img.rgb[k]), 0.5 / 65535 + 1e-7) << k;
    std::filesystem::remove(path);
}

TEST(ImageIo, ExrKeepsFloatColours) {
    const Image img = Ramp(5, 2, 0.123456789, -0.25);  // negative and above 1: unclipped
    const std::string path = TempPath("frame.exr");
    WriteImage(img, path);
    const RgbImage back = ReadRgbImage(path);
    for (std::size_t k = 0; k < img.rgb.size(); ++k) EXPECT_EQ(back.rgb[k], float(img.rgb[k])) << k;
    std::filesystem::remove(path);
}

TEST(ImageIo, AnUnknownExtensionIsAnErrorNamingTheFile) {
    try {
        WriteImage(Image(2, 2, Vec3(0)), TempPath("frame.bmpx"));
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("frame.bmpx"), std::string::npos) << e.what();
    }
    EXPECT_THROW(ReadRgbImage(TempPath("does-not-exist.png")), InputError);
}

TEST(ImageIo, SrgbTransferFunctionAtKnownPoints) {
    EXPECT_EQ(LinearToSrgb(0.0), 0.0);
    EXPECT_NEAR(LinearToSrgb(1.0), 1.0, 1e-12);
    EXPECT_NEAR(LinearToSrgb(0.0031308), 12.92 * 0.0031308, 1e-7);  // the linear segment's end
    EXPECT_NEAR(LinearToSrgb(0.5), 1.055 * std::pow(0.5, 1 / 2.4) - 0.055, 1e-12);
}

}  // namespace
}  // namespace slr
