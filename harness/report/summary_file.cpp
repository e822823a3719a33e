// SPDX-License-Identifier: MIT
#include "harness/report/summary_file.h"

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "harness/errors.h"

namespace slr {

void WriteJsonAtomically(const std::string& path, const nlohmann::json& document) {
    const std::filesystem::path p(path);
    if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
    const std::string temporary = path + ".tmp";
    {
        std::ofstream out(temporary, std::ios::trunc);
        out << document.dump(1) << "\n";
        out.flush();
        if (!out) throw InputError(temporary + ": cannot write the summary");
    }
    std::error_code ec;
    std::filesystem::rename(temporary, path, ec);
    if (ec) throw InputError(path + ": cannot replace the summary (" + ec.message() + ")");
}

nlohmann::json ReadJsonFile(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError(path + ": cannot read the file");
    try {
        return nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
        throw InputError(path + ": not JSON (" + std::string(e.what()) + ")");
    }
}

}  // namespace slr
