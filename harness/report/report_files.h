// SPDX-License-Identifier: MIT
// The files of a cross-check's report folder, written once each: a preview PNG whose bytes are
// those of one already written for the same scene (a target's frame that is the reference's,
// two targets' equal error maps) is not written again, its name is the earlier one's; and text
// (the exported .pov) gzip-compressed. What keeps the report small enough to keep as a CI
// artifact (docs/report.md).
#pragma once

#include <map>
#include <string>

#include "harness/io/image_io.h"

namespace slr {

class ReportFiles {
public:
    explicit ReportFiles(std::string dir) : dir_(std::move(dir)) {}
    // Writes DIR/NAME (WritePreviewPng), or keeps the earlier file of the same bytes; returns
    // the name the page refers to.
    std::string Png(const RgbImage& image, const std::string& name, bool srgb);
    // Writes DIR/NAME (NAME ends in .gz), gzip's format; throws InputError if it cannot.
    void Gzip(const std::string& text, const std::string& name) const;
    void Forget() { written_.clear(); }  // the next scene: its files are its own

private:
    std::string dir_;
    std::map<std::string, std::string> written_;  // bytes -> name
};

}  // namespace slr
