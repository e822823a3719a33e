// SPDX-License-Identifier: MIT
// Image comparison metrics and evidence images.
#include "harness/io/image_compare.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#if SLR_WITH_OPENIMAGEIO
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#endif

#include "harness/errors.h"

namespace slr {
namespace {

#if SLR_WITH_OPENIMAGEIO
OIIO::ImageBuf Wrap(const RgbImage& img) {
    OIIO::ImageSpec spec(img.width, img.height, 3, OIIO::TypeDesc::FLOAT);
    return OIIO::ImageBuf(spec, const_cast<float*>(img.rgb.data()));
}
#endif

// Black -> red -> yellow -> white for t in [0, 1].
void Ramp(double t, float* rgb) {
    t = std::clamp(t, 0.0, 1.0);
    rgb[0] = float(std::min(1.0, 3 * t));
    rgb[1] = float(std::clamp(3 * t - 1, 0.0, 1.0));
    rgb[2] = float(std::clamp(3 * t - 2, 0.0, 1.0));
}

}  // namespace

const char* Name(Metric m) {
    switch (m) {
        case Metric::kExact:
            return "exact";
        case Metric::kMaxAbs:
            return "maxabs";
        case Metric::kPercentOver:
            return "percent";
        case Metric::kEdge:
            return "edge";
    }
    return "?";
}

bool ParseMetric(const std::string& name, Metric* out) {
    for (Metric m : {Metric::kExact, Metric::kMaxAbs, Metric::kPercentOver, Metric::kEdge})
        if (name == Name(m)) return *out = m, true;
    return false;
}

std::string CompareResult::Summary() const {
    std::ostringstream s;
    s << "metric=" << metric << " threshold=" << threshold << " " << (passed ? "PASS" : "FAIL") << ": " << failing
      << " failing of " << pixels << " pixels (" << over << " over threshold";
    if (edgePixels > 0)
        s << "; " << edgePixels << " edge pixels: " << edgeMatched << " matched either side, " << edgeUnmatched
          << " unmatched";
    else if (edgeMatched > 0)
        s << ", " << edgeMatched << " passed by the edge rule";
    s << "); max " << maxError << " at (" << maxX << "," << maxY << ") channel " << maxChannel << ", mean " << meanError
      << ", rms " << rmsError << ", PSNR " << psnr << " dB";
    if (!passed && !firstFailing.empty()) {
        s << "; failing pixels:";
        for (const auto& p : firstFailing) s << " (" << p[0] << "," << p[1] << ")";
    }
    return s.str();
}

CompareResult CompareImages(const RgbImage& a, const RgbImage& b, const CompareSpec& spec, const EdgeRanges* edges,
                            RgbImage* errorMap) {
    CompareResult r;
    r.metric = Name(spec.metric);
    r.threshold = spec.threshold;
    r.pixels = std::size_t(a.width) * std::size_t(a.height);
    if (a.width != b.width || a.height != b.height) {
        r.failing = r.pixels;
        return r;
    }
    // The summary statistics are OpenImageIO's.
#if SLR_WITH_OPENIMAGEIO
    const OIIO::ImageBuf ba = Wrap(a), bb = Wrap(b);
    const auto stats = OIIO::ImageBufAlgo::compare(ba, bb, float(spec.threshold), float(spec.threshold));
    r.maxError = stats.maxerror;
    r.meanError = stats.meanerror;
    r.rmsError = stats.rms_error;
    r.psnr = stats.PSNR;
    r.maxX = stats.maxx;
    r.maxY = stats.maxy;
    r.maxChannel = stats.maxc;
#else
    throw InputError("image comparison: this build of slr has no OpenImageIO (SLR_WITH_OPENIMAGEIO=OFF)");
#endif

    if (errorMap) {
        errorMap->width = a.width;
        errorMap->height = a.height;
        errorMap->rgb.assign(a.rgb.size(), 0.0f);
    }
    // The edge rule: the value lies within the range of a's values in the neighbourhood (either
    // side of the edge, or a blend of them), widened by the threshold.
    auto near = [&](int i, int j, int c, double value) {
        if (edges) {
            const std::size_t k = edges->Index(i, j);
            return value >= edges->range[k + std::size_t(c)] - spec.threshold &&
                   value <= edges->range[k + 3 + std::size_t(c)] + spec.threshold;
        }
        double lo = 1e300, hi = -1e300;
        for (int dj = -spec.radius; dj <= spec.radius; ++dj)
            for (int di = -spec.radius; di <= spec.radius; ++di) {
                const int x = i + di, y = j + dj;
                if (x < 0 || y < 0 || x >= a.width || y >= a.height) continue;
                lo = std::min(lo, double(a.At(x, y, c)));
                hi = std::max(hi, double(a.At(x, y, c)));
            }
        return value >= lo - spec.threshold && value <= hi + spec.threshold;
    };
    for (int j = 0; j < a.height; ++j) {
        for (int i = 0; i < a.width; ++i) {
            double worst = 0;
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::abs(double(a.At(i, j, c)) - double(b.At(i, j, c))));
            const bool over = spec.metric == Metric::kExact ? worst > 0 : worst > spec.threshold;
            const bool isEdge = spec.metric == Metric::kEdge && (!edges || edges->IsEdge(i, j));
            r.edgePixels += isEdge && edges;
            bool edgeOk = false;
            if (over) {
                ++r.over;
                if (isEdge) {
                    edgeOk = true;
                    for (int c = 0; c < 3 && edgeOk; ++c) edgeOk = near(i, j, c, b.At(i, j, c));
                }
                if (edgeOk) ++r.edgeMatched;
                if (isEdge && !edgeOk && edges) ++r.edgeUnmatched;
                const bool fails =
                    spec.metric == Metric::kEdge ? !edgeOk && !(isEdge && edges) : spec.metric != Metric::kPercentOver;
                if (fails && r.firstFailing.size() < 8) r.firstFailing.push_back({i, j});
                if ((fails || (isEdge && !edgeOk)) && r.failingPixels.size() < (1u << 20))
                    r.failingPixels.push_back({i, j});
            }
            if (errorMap && worst > 0) {
                float* px = &errorMap->rgb[(std::size_t(j) * std::size_t(a.width) + std::size_t(i)) * 3];
                if (edgeOk) {
                    px[2] = 1.0f;
                } else {
                    // log scale: 1 LSB -> 0.25, 4096 LSB -> 1.
                    Ramp(0.25 + 0.75 * std::log2(std::max(worst * 65535, 1.0)) / 12.0, px);
                }
            }
        }
    }
    switch (spec.metric) {
        case Metric::kExact:
        case Metric::kMaxAbs:
            r.failing = r.over;
            break;
        case Metric::kPercentOver:
            r.failing = 100.0 * double(r.over) / double(r.pixels) > spec.percent ? r.over : 0;
            break;
        case Metric::kEdge:
            r.failing = r.over - r.edgeMatched - r.edgeUnmatched;
            break;
    }
    r.passed = r.failing == 0;
    return r;
}

RgbImage Quantize16(const Image& image) {
    RgbImage out = ToRgb(image);
    for (std::size_t i = 0; i < out.rgb.size(); ++i)
        out.rgb[i] = float(std::floor(std::clamp(image.rgb[i], 0.0, 1.0) * 65535 + 0.5) / 65535);
    return out;
}

RgbImage RatioMap(int width, int height, const std::vector<double>& ratio) {
    RgbImage out;
    out.width = width;
    out.height = height;
    out.rgb.assign(std::size_t(width) * std::size_t(height) * 3, 0.0f);
    for (std::size_t i = 0; i < ratio.size(); ++i)
        if (ratio[i] > 0) Ramp(ratio[i] / 2, &out.rgb[3 * i]);
    return out;
}

}  // namespace slr
