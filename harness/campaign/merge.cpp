// SPDX-License-Identifier: MIT
#include "harness/campaign/merge.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "harness/errors.h"
#include "harness/report/junit.h"
#include "harness/report/report.h"
#include "harness/report/summary_file.h"

namespace slr {
namespace {

namespace fs = std::filesystem;

struct ShardSummary {
    std::string dir;
    nlohmann::json json;
    int index = 0;
    bool complete = false;
    std::string crash;  // the shard's crashed-case.txt, if it has one
};

template <typename T>
T Field(const nlohmann::json& j, const char* key, const std::string& where) {
    const auto it = j.find(key);
    if (it == j.end()) throw InputError(where + ": no '" + key + "' (not a summary of slr fuzz or slr crosscheck)");
    try {
        return it->get<T>();
    } catch (const nlohmann::json::exception&) {
        throw InputError(where + ": '" + key + "' has the wrong type");
    }
}

std::string ReadText(const fs::path& path) {
    std::ifstream in(path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// Where a path a shard wrote (relative to its working folder, as the merge's) is seen from OUT.
std::string FromOut(const std::string& path, const std::string& out) {
    std::error_code ec;
    const fs::path rel = fs::relative(fs::absolute(path, ec), fs::absolute(out, ec), ec);
    return ec ? path : rel.string();
}

std::string Number(double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
}

// Adds b's numbers into a, field by field (objects of counts).
void AddCounts(nlohmann::json& a, const nlohmann::json& b) {
    for (auto it = b.begin(); it != b.end(); ++it) {
        if (!it.value().is_number()) continue;
        if (a.contains(it.key()))
            a[it.key()] = a[it.key()].get<std::uint64_t>() + it.value().get<std::uint64_t>();
        else
            a[it.key()] = it.value();
    }
}

void TakeMaxima(nlohmann::json& a, const nlohmann::json& b) {
    for (auto it = b.begin(); it != b.end(); ++it)
        if (!a.contains(it.key()) || a[it.key()].get<double>() < it.value().get<double>()) a[it.key()] = it.value();
}

// Which of [0, count) have no shard, and which shards stopped early.
void ListGaps(const std::vector<ShardSummary>& shards, int count, nlohmann::json& merged,
              std::vector<std::string>& lines, int& status) {
    std::set<int> present;
    std::vector<int> missing, incomplete;
    for (const auto& s : shards) {
        present.insert(s.index);
        if (!s.complete) incomplete.push_back(s.index);
    }
    for (int i = 0; i < count; ++i)
        if (!present.count(i)) missing.push_back(i);
    std::sort(incomplete.begin(), incomplete.end());
    merged["missing_shards"] = missing;
    merged["incomplete_shards"] = incomplete;
    auto list = [](const std::vector<int>& v) {
        std::string s;
        for (int i : v) s += (s.empty() ? "" : ", ") + std::to_string(i);
        return s;
    };
    if (!missing.empty()) {
        lines.push_back("MISSING shards (no summary): " + list(missing));
        status = kMergeIncomplete;
    }
    if (!incomplete.empty()) {
        lines.push_back("INCOMPLETE shards (stopped before their end: killed, out of time or crashed): " +
                        list(incomplete));
        status = kMergeIncomplete;
    }
}

void WritePage(const std::string& path, const std::string& html) {
    std::ofstream out(path);
    out << html;
    if (!out) throw InputError(path + ": cannot write the page");
}

// ----- fuzz campaigns -------------------------------------------------------------------------

struct Signature {
    std::uint64_t cases = 0;
    std::set<int> shards;
    nlohmann::json best;  // the failure record with the smallest reduced repro
    int bestShard = 0;
};

bool Smaller(const nlohmann::json& a, const nlohmann::json& b) {
    // Reduced beats unreduced; then fewer triangles, then fewer lights, then the earlier case.
    const bool ra = a.contains("reduced_scene"), rb = b.contains("reduced_scene");
    if (ra != rb) return ra;
    if (ra) {
        const auto ka =
            std::make_tuple(a["reduced_triangles"].get<std::uint64_t>(), a["reduced_lights"].get<std::uint64_t>());
        const auto kb =
            std::make_tuple(b["reduced_triangles"].get<std::uint64_t>(), b["reduced_lights"].get<std::uint64_t>());
        if (ka != kb) return ka < kb;
    }
    return a["first_case"].get<std::uint64_t>() < b["first_case"].get<std::uint64_t>();
}

std::string FuzzPage(const nlohmann::json& m, const std::map<std::string, Signature>& signatures,
                     const std::vector<ShardSummary>& shards, const std::string& out, int status) {
    std::ostringstream h;
    const char* verdict = status == kMergePassed ? "pass" : status == kMergeFailed ? "FAILURES" : "INCOMPLETE";
    h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>slr fuzz campaign</title>\n<style>"
      << kReportCss << "</style></head><body>\n<h1>slr fuzz campaign, seed " << m["seed"].get<std::uint64_t>() << ": "
      << verdict << "</h1>\n<p>" << m["cases"].get<std::uint64_t>() << " cases in " << m["shards"].get<int>()
      << " shards (" << shards.size() << " summaries), " << m["failing_cases"].get<std::uint64_t>()
      << " failing; together " << Number(m["cases_per_second"].get<double>()) << " cases/s.</p>\n";
    if (!m["missing_shards"].empty() || !m["incomplete_shards"].empty())
        h << "<p class=\"fail\">missing shards: " << HtmlEscape(m["missing_shards"].dump())
          << "; incomplete shards: " << HtmlEscape(m["incomplete_shards"].dump()) << "</p>\n";
    h << "<h2>Failures by signature</h2>\n";
    if (signatures.empty())
        h << "<p class=\"pass\">none</p>\n";
    else {
        h << "<table><tr><th>signature</th><th>cases</th><th>shards</th><th>smallest repro</th></tr>\n";
        for (const auto& [sig, s] : signatures) {
            std::string shardList;
            for (int i : s.shards) shardList += (shardList.empty() ? "" : ", ") + std::to_string(i);
            h << "<tr class=\"fail\"><td>" << HtmlEscape(sig) << "</td><td>" << s.cases << "</td><td>" << shardList
              << "</td><td>";
            if (s.best.contains("reduced_scene")) {
                const std::string scene = s.best["reduced_scene"].get<std::string>();
                h << "<a href=\"" << HtmlEscape(FromOut(scene, out)) << "\">"
                  << s.best["reduced_triangles"].get<std::uint64_t>() << " triangle(s), "
                  << s.best["reduced_lights"].get<std::uint64_t>() << " light(s)</a><br><code>"
                  << HtmlEscape(s.best["repro"].get<std::string>()) << "</code>";
            } else if (s.best.contains("first_case_dir")) {
                const std::string dir = s.best["first_case_dir"].get<std::string>();
                h << "<a href=\"" << HtmlEscape(FromOut(dir + "/scene.json", out)) << "\">case "
                  << s.best["first_case"].get<std::uint64_t>() << " (not reduced)</a>";
            }
            if (s.best.contains("crash")) h << "<pre>" << HtmlEscape(s.best["crash"].get<std::string>()) << "</pre>";
            h << "</td></tr>\n";
        }
        h << "</table>\n";
    }
    h << "<h2>Shards</h2>\n<table><tr><th>shard</th><th>folder</th><th>cases</th><th>seconds</th><th>cases/s</th>"
         "<th>failing</th><th>state</th></tr>\n";
    for (const auto& s : shards) {
        const auto& j = s.json;
        const std::string state = !s.crash.empty() ? "crashed" : s.complete ? "complete" : "incomplete";
        h << "<tr class=\"" << (state == "complete" && j["failing_cases"].get<std::uint64_t>() == 0 ? "pass" : "fail")
          << "\"><td>" << s.index << "</td><td>" << HtmlEscape(s.dir) << "</td><td>" << j["cases"].get<std::uint64_t>()
          << "</td><td>" << Number(j["seconds"].get<double>()) << "</td><td>"
          << Number(j["cases_per_second"].get<double>()) << "</td><td>" << j["failing_cases"].get<std::uint64_t>()
          << "</td><td>" << state << "</td></tr>\n";
    }
    for (int i : m["missing_shards"])
        h << "<tr class=\"fail\"><td>" << i << "</td><td colspan=\"6\">missing</td></tr>\n";
    h << "</table>\n<h2>Max |simd - reference| / bound per target</h2>\n<table>";
    for (const auto& [t, w] : m["max_error_over_bound"].items())
        h << "<tr><td>" << HtmlEscape(t) << "</td><td>" << Number(w.get<double>()) << "</td></tr>";
    h << "</table>\n<h2>Oracle counts</h2>\n<pre>" << HtmlEscape(m["checked"].dump(1))
      << "\nambiguous: " << HtmlEscape(m["ambiguous"].dump(1)) << "</pre>\n</body></html>\n";
    return h.str();
}

MergeResult MergeFuzz(std::vector<ShardSummary>& shards, const MergeOptions& options) {
    const nlohmann::json& first = shards.front().json;
    const std::string where0 = shards.front().dir + "/summary.json";
    const auto seed = Field<std::uint64_t>(first, "seed", where0);
    const int maxTriangles = Field<int>(first, "max_triangles", where0);
    int count = options.shards > 0 ? options.shards : Field<int>(first, "shards", where0);
    MergeResult r;
    nlohmann::json& m = r.summary;
    m["kind"] = "fuzz";
    m["seed"] = seed;
    m["max_triangles"] = maxTriangles;
    m["shards"] = count;
    nlohmann::json ambiguous = nlohmann::json::object(), checked = nlohmann::json::object(),
                   shadowCases = nlohmann::json::object(), polygonCounts = nlohmann::json::object(),
                   glCounts = nlohmann::json::object(), worst = nlohmann::json::object(),
                   perShard = nlohmann::json::array();
    std::uint64_t cases = 0, failing = 0, covered = 0;
    double seconds = 0, rate = 0;
    std::map<std::string, Signature> signatures;
    for (auto& s : shards) {
        const std::string where = s.dir + "/summary.json";
        const nlohmann::json& j = s.json;
        if (Field<std::uint64_t>(j, "seed", where) != seed)
            throw InputError(where + ": seed " + std::to_string(j["seed"].get<std::uint64_t>()) + ", not " +
                             std::to_string(seed) + " like " + where0 + " (another campaign)");
        if (Field<int>(j, "max_triangles", where) != maxTriangles)
            throw InputError(where + ": --max-triangles differs from " + where0 + "'s (another campaign)");
        if (Field<int>(j, "shards", where) != count)
            throw InputError(where + ": a campaign of " + std::to_string(j["shards"].get<int>()) + " shards, not " +
                             std::to_string(count));
        cases += Field<std::uint64_t>(j, "cases", where);
        failing += Field<std::uint64_t>(j, "failing_cases", where);
        covered += Field<std::uint64_t>(j, "covered_samples", where);
        seconds = std::max(seconds, Field<double>(j, "seconds", where));
        rate += Field<double>(j, "cases_per_second", where);
        AddCounts(ambiguous, Field<nlohmann::json>(j, "ambiguous", where));
        AddCounts(checked, Field<nlohmann::json>(j, "checked", where));
        AddCounts(shadowCases, Field<nlohmann::json>(j, "shadow_cases", where));
        if (j.contains("polygons")) AddCounts(polygonCounts, j["polygons"]);  // (summaries before polygons have none)
        if (j.contains("gl")) AddCounts(glCounts, j["gl"]);                   // (summaries before the GL leg have none)
        TakeMaxima(worst, Field<nlohmann::json>(j, "max_error_over_bound", where));
        const auto shardFailures = Field<nlohmann::json>(j, "failures", where);
        for (const auto& [sig, f] : shardFailures.items()) {
            Signature& g = signatures[sig];
            g.cases += Field<std::uint64_t>(f, "cases", where);
            g.shards.insert(s.index);
            if (g.best.is_null() || Smaller(f, g.best)) g.best = f, g.bestShard = s.index;
        }
        if (!s.crash.empty()) {
            // The case it died in is not among its counted cases: one failing case more.
            const std::string signal = s.crash.substr(0, s.crash.find('\n'));
            Signature& g = signatures["crash (" + signal + ")"];
            ++g.cases, ++failing;
            g.shards.insert(s.index);
            if (g.best.is_null()) g.best = {{"crash", s.crash}, {"first_case", 0}}, g.bestShard = s.index;
        }
        perShard.push_back({{"shard", s.index},
                            {"dir", s.dir},
                            {"cases", j["cases"]},
                            {"seconds", j["seconds"]},
                            {"cases_per_second", j["cases_per_second"]},
                            {"failing_cases", j["failing_cases"]},
                            {"complete", s.complete},
                            {"crashed", !s.crash.empty()}});
    }
    m["cases"] = cases;
    m["failing_cases"] = failing;
    m["covered_samples"] = covered;
    m["seconds"] = seconds;
    m["cases_per_second"] = rate;
    m["ambiguous"] = ambiguous;
    m["checked"] = checked;
    m["shadow_cases"] = shadowCases;
    m["polygons"] = polygonCounts;
    m["gl"] = glCounts;
    m["max_error_over_bound"] = worst;
    m["shard_results"] = perShard;
    nlohmann::json failures = nlohmann::json::object();
    for (const auto& [sig, g] : signatures) {
        nlohmann::json f = g.best;
        f["cases"] = g.cases;
        f["shards"] = std::vector<int>(g.shards.begin(), g.shards.end());
        f["smallest_from_shard"] = g.bestShard;
        failures[sig] = f;
    }
    m["failures"] = failures;

    std::ostringstream head;
    head << "fuzz campaign, seed " << seed << ": " << cases << " cases from " << shards.size() << " of " << count
         << " shards (" << Number(rate) << " cases/s together), " << failing << " failing";
    r.lines.push_back(head.str());
    for (const auto& [t, w] : worst.items())
        r.lines.push_back("  " + t + ": max |simd - reference| / bound = " + Number(w.get<double>()));
    for (const auto& [sig, f] : failures.items()) {
        std::string line = "failure '" + sig + "': " + std::to_string(f["cases"].get<std::uint64_t>()) + " case(s)";
        if (f.contains("repro"))
            line += "; smallest: " + std::to_string(f["reduced_triangles"].get<std::uint64_t>()) +
                    " triangle(s): " + f["repro"].get<std::string>();
        else if (f.contains("crash"))
            line += " in shard " + std::to_string(f["smallest_from_shard"].get<int>()) +
                    " (its crashed-case.txt: " + "the case and how to save its scene)";
        r.lines.push_back(line);
    }
    r.exitStatus = failing > 0 ? kMergeFailed : kMergePassed;
    ListGaps(shards, count, m, r.lines, r.exitStatus);
    m["exit_status"] = r.exitStatus;
    fs::create_directories(options.out);
    WriteJsonAtomically(options.out + "/summary.json", m);
    WritePage(options.out + "/index.html", FuzzPage(m, signatures, shards, options.out, r.exitStatus));
    return r;
}

// ----- cross-checks --------------------------------------------------------------------------

MergeResult MergeCrosscheck(std::vector<ShardSummary>& shards, const MergeOptions& options) {
    const nlohmann::json& first = shards.front().json;
    const std::string where0 = shards.front().dir + "/summary.json";
    const int count = options.shards > 0 ? options.shards : Field<int>(first, "shards", where0);
    const auto suiteSize = Field<std::size_t>(first, "suite_size", where0);
    MergeResult r;
    nlohmann::json& m = r.summary;
    Report report;
    report.title =
        "slr cross-check (" + std::to_string(shards.size()) + " of " + std::to_string(count) + " shards merged)";
    report.targets = Field<std::vector<std::string>>(first, "targets", where0);
    fs::create_directories(options.out);
    std::vector<std::string> unchecked;
    nlohmann::json perShard = nlohmann::json::array();
    for (auto& s : shards) {
        const std::string where = s.dir + "/summary.json";
        if (Field<int>(s.json, "shards", where) != count)
            throw InputError(where + ": a suite split in " + std::to_string(s.json["shards"].get<int>()) +
                             " shards, not " + std::to_string(count));
        if (Field<std::size_t>(s.json, "suite_size", where) != suiteSize)
            throw InputError(where + ": a suite of " + std::to_string(s.json["suite_size"].get<std::size_t>()) +
                             " scenes, not " + std::to_string(suiteSize) + " like " + where0 + " (another suite)");
        std::set<std::size_t> done;
        std::size_t failing = 0;
        for (const auto& sj : Field<nlohmann::json>(s.json, "scenes", where)) {
            SceneReport scene = SceneReportFromJson(sj);
            done.insert(scene.suiteIndex);
            failing += !scene.Passed();
            for (const std::string& f : scene.Files()) {
                std::error_code ec;
                const fs::path from = fs::path(s.dir) / f;
                if (fs::exists(from))
                    fs::copy_file(from, fs::path(options.out) / f, fs::copy_options::overwrite_existing, ec);
                if (ec) throw InputError((fs::path(options.out) / f).string() + ": cannot copy (" + ec.message() + ")");
            }
            report.scenes.push_back(std::move(scene));
        }
        for (const auto& a : Field<nlohmann::json>(s.json, "assigned", where))
            if (!done.count(Field<std::size_t>(a, "suite_index", where)))
                unchecked.push_back(Field<std::string>(a, "path", where) + " (shard " + std::to_string(s.index) + ")");
        for (const auto& sec : Field<nlohmann::json>(s.json, "sections", where)) {
            ReportSection section = ReportSectionFromJson(sec);
            section.title = "shard " + std::to_string(s.index) + ": " + section.title;
            for (auto& [text, href] : section.links) href = FromOut((fs::path(s.dir) / href).string(), options.out);
            report.sections.push_back(std::move(section));
        }
        perShard.push_back({{"shard", s.index},
                            {"dir", s.dir},
                            {"scenes", done.size()},
                            {"failing_scenes", failing},
                            {"seconds", Field<double>(s.json, "seconds", where)},
                            {"complete", s.complete}});
    }
    std::stable_sort(report.scenes.begin(), report.scenes.end(),
                     [](const SceneReport& a, const SceneReport& b) { return a.suiteIndex < b.suiteIndex; });
    const ScenesSummary summary = SummarizeScenes(report.scenes);
    const std::size_t failingScenes = summary.failing;
    const auto& worst = summary.maxErrorOverBound;
    m["kind"] = "crosscheck";
    m["shards"] = count;
    m["suite_size"] = suiteSize;
    m["targets"] = report.targets;
    m["scenes"] = summary.records;
    m["failing_scenes"] = failingScenes;
    m["unchecked_scenes"] = unchecked;
    m["max_error_over_bound"] = worst;
    m["shard_results"] = perShard;
    m["passed"] = report.Passed();
    WriteReport(report, options.out);

    r.lines.push_back("cross-check: " + std::to_string(report.scenes.size()) + " of " + std::to_string(suiteSize) +
                      " scenes from " + std::to_string(shards.size()) + " of " + std::to_string(count) + " shards, " +
                      std::to_string(failingScenes) + " failing; report: " + options.out + "/index.html");
    for (const auto& [t, w] : worst)
        r.lines.push_back("  simd " + t + ": max |simd - reference| / bound = " + Number(w));
    for (const auto& s : report.scenes)
        if (!s.Passed()) r.lines.push_back("FAIL " + s.name + (s.error.empty() ? "" : ": " + s.error));
    for (const auto& sec : report.sections)
        if (!sec.passed) r.lines.push_back("FAIL " + sec.title);
    for (const auto& u : unchecked) r.lines.push_back("not checked: " + u);
    r.exitStatus = report.Passed() ? kMergePassed : kMergeFailed;
    ListGaps(shards, count, m, r.lines, r.exitStatus);
    if (!unchecked.empty()) r.exitStatus = kMergeIncomplete;
    m["exit_status"] = r.exitStatus;
    WriteJsonAtomically(options.out + "/summary.json", m);
    return r;
}

}  // namespace

MergeResult MergeShards(const MergeOptions& options) {
    if (options.dirs.empty()) throw InputError("merge: give the shards' output folders");
    if (options.shards < 0) throw InputError("merge: --shards must be >= 1");
    std::vector<ShardSummary> shards;
    std::vector<std::string> unreadable;
    std::string kind;
    std::map<int, std::string> seen;
    for (const auto& dir : options.dirs) {
        const fs::path path = fs::path(dir) / "summary.json";
        if (!fs::exists(path)) {
            // A shard that never started (or its folder's name in a glob that matched nothing).
            unreadable.push_back(dir);
            continue;
        }
        ShardSummary s;
        s.dir = dir;
        s.json = ReadJsonFile(path.string());
        if (!s.json.is_object()) throw InputError(path.string() + ": not a summary of slr fuzz or slr crosscheck");
        const auto k = Field<std::string>(s.json, "kind", path.string());
        if (k != "fuzz" && k != "crosscheck")
            throw InputError(path.string() + ": kind '" + k + "' is neither fuzz nor crosscheck");
        if (s.json.contains("merged_from") || s.json.contains("exit_status"))
            throw InputError(path.string() + ": already a merged summary");
        if (kind.empty()) kind = k;
        if (k != kind) throw InputError(path.string() + ": a " + k + " summary among " + kind + " summaries");
        s.index = Field<int>(s.json, "shard", path.string());
        s.complete = Field<bool>(s.json, "complete", path.string());
        if (const auto [it, fresh] = seen.emplace(s.index, dir); !fresh)
            throw InputError(dir + ": shard " + std::to_string(s.index) + " again (also in " + it->second + ")");
        const fs::path crash = fs::path(dir) / "crashed-case.txt";
        if (fs::exists(crash)) s.crash = ReadText(crash);
        shards.push_back(std::move(s));
    }
    if (shards.empty())
        throw InputError("merge: none of the " + std::to_string(options.dirs.size()) +
                         " folders has a summary.json (did the shards run?)");
    std::sort(shards.begin(), shards.end(),
              [](const ShardSummary& a, const ShardSummary& b) { return a.index < b.index; });
    const int count =
        options.shards > 0 ? options.shards : Field<int>(shards.front().json, "shards", shards.front().dir);
    for (const auto& s : shards)
        if (const int n = Field<int>(s.json, "shards", s.dir); n != count)
            throw InputError(s.dir + "/summary.json: a campaign of " + std::to_string(n) + " shards, not " +
                             std::to_string(count) +
                             (options.shards > 0 ? " (--shards)" : " like " + shards.front().dir));
    for (const auto& s : shards)
        if (s.index < 0 || s.index >= count)
            throw InputError(s.dir + ": shard " + std::to_string(s.index) + " of a campaign of " +
                             std::to_string(count));
    MergeResult r = kind == "fuzz" ? MergeFuzz(shards, options) : MergeCrosscheck(shards, options);
    std::vector<std::string> dirs;
    for (const auto& s : shards) dirs.push_back(s.dir);
    r.summary["merged_from"] = dirs;
    r.summary["folders_without_summary"] = unreadable;
    for (const auto& d : unreadable) r.lines.push_back("no summary.json in " + d);
    WriteJsonAtomically(options.out + "/summary.json", r.summary);
    return r;
}

int RunMerge(const MergeOptions& options) {
    const MergeResult r = MergeShards(options);
    if (!options.junit.empty()) WriteJunitFile(r.summary, options.out, options.junit);
    for (const auto& line : r.lines) std::printf("%s\n", line.c_str());
    std::printf("merged summary: %s/summary.json, page: %s/index.html\n", options.out.c_str(), options.out.c_str());
    return r.exitStatus;
}

}  // namespace slr
