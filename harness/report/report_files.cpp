// SPDX-License-Identifier: MIT
#include "harness/report/report_files.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "harness/errors.h"
#if SLR_WITH_ZLIB
#include <zlib.h>
#endif

namespace slr {

std::string ReportFiles::Png(const RgbImage& image, const std::string& name, bool srgb) {
    const std::string path = dir_ + "/" + name;
    WritePreviewPng(image, path, srgb);
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in && !in.eof()) throw InputError(path + ": cannot read back the image");
    const auto [it, fresh] = written_.emplace(std::move(bytes), name);
    if (fresh) return name;
    std::error_code ec;
    std::filesystem::remove(path, ec);
    return it->second;
}

void ReportFiles::Gzip(const std::string& text, const std::string& name) const {
    const std::string path = dir_ + "/" + name;
#if !SLR_WITH_ZLIB
    (void)text;
    throw InputError(path + ": this slr was built without zlib (SLR_WITH_ZLIB=OFF)");
#else
    gzFile f = gzopen(path.c_str(), "wb9");
    if (!f) throw InputError(path + ": cannot write the file");
    const bool written = text.empty() || gzwrite(f, text.data(), unsigned(text.size())) == int(text.size());
    if (gzclose(f) != Z_OK || !written) throw InputError(path + ": cannot write the file");
#endif
}

}  // namespace slr
