// SPDX-License-Identifier: MIT
#include "harness/report/junit.h"

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/errors.h"
#include <unistd.h>

namespace slr {
namespace {

// XML 1.0 text: the five entities, and no control characters but tab and newline (a reader
// rejects the document otherwise; a kernel's crash text may hold any byte).
std::string Xml(const std::string& s) {
    std::string out;
    out.reserve(s.size());
    for (char c : s) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '&')
            out += "&amp;";
        else if (c == '<')
            out += "&lt;";
        else if (c == '>')
            out += "&gt;";
        else if (c == '"')
            out += "&quot;";
        else if (c == '\'')
            out += "&apos;";
        else if (u < 0x20 && c != '\n' && c != '\t')
            out += ' ';
        else
            out += c;
    }
    return out;
}

std::string Seconds(double s) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3f", s > 0 ? s : 0.0);
    return text;
}

template <typename T>
T Get(const nlohmann::json& j, const char* key, T fallback) {
    const auto it = j.find(key);
    if (it == j.end() || it->is_null()) return fallback;
    try {
        return it->get<T>();
    } catch (const nlohmann::json::exception&) {
        return fallback;
    }
}

struct TestCase {
    std::string classname, name;
    double seconds = 0;
    enum class Outcome { kPassed, kFailed, kError, kSkipped } outcome = Outcome::kPassed;
    std::string message, type, text;  // of the failure, error or skip
    std::string systemOut;
};

std::string ReadSmallFile(const std::filesystem::path& p) {
    std::ifstream in(p);
    if (!in) return "";
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.size() > 16384) text = text.substr(0, 16384) + "\n...";
    return text;
}

// A failing case's own account (harness/fuzz/run.cpp writes it beside the case's scene.json).
std::string FailureText(const std::string& caseDir, const std::string& outDir) {
    if (caseDir.empty()) return "";
    std::string text = ReadSmallFile(std::filesystem::path(caseDir) / "failure.txt");
    if (text.empty()) text = ReadSmallFile(std::filesystem::path(outDir) / caseDir / "failure.txt");
    return text;
}

std::vector<TestCase> FuzzCases(const nlohmann::json& s, const std::string& outDir) {
    std::vector<TestCase> out;
    const auto seed = Get<std::uint64_t>(s, "seed", 0);
    const std::string classname = "slr.fuzz.seed" + std::to_string(seed);
    TestCase campaign;
    campaign.classname = classname;
    campaign.name = "campaign";
    campaign.seconds = Get<double>(s, "seconds", 0);
    const auto cases = Get<std::uint64_t>(s, "cases", 0);
    campaign.systemOut =
        std::to_string(cases) + " cases, " + std::to_string(Get<std::uint64_t>(s, "failing_cases", 0)) + " failing, " +
        Get<nlohmann::json>(s, "max_error_over_bound", nlohmann::json::object()).dump() + " max error/bound per target";
    // One run: "complete"; a merge: its missing and incomplete shards.
    const auto missing = Get<nlohmann::json>(s, "missing_shards", nlohmann::json::array());
    const auto incomplete = Get<nlohmann::json>(s, "incomplete_shards", nlohmann::json::array());
    if (s.contains("complete") && !Get<bool>(s, "complete", false)) {
        campaign.outcome = TestCase::Outcome::kError;
        campaign.type = "incomplete";
        campaign.message = "the campaign stopped after " + std::to_string(cases) + " cases, before its end";
    } else if (!missing.empty() || !incomplete.empty()) {
        campaign.outcome = TestCase::Outcome::kError;
        campaign.type = "incomplete";
        campaign.message = "missing shards " + missing.dump() + ", incomplete shards " + incomplete.dump();
    }
    out.push_back(campaign);
    const auto failures = Get<nlohmann::json>(s, "failures", nlohmann::json::object());
    for (const auto& [signature, f] : failures.items()) {
        TestCase t;
        t.classname = classname;
        t.name = signature;
        t.outcome = TestCase::Outcome::kFailed;
        t.type = signature.substr(0, signature.find(" / "));
        const auto firstCase = Get<std::uint64_t>(f, "first_case", 0);
        const std::string repro = Get<std::string>(f, "repro", "");
        const std::string reduced = Get<std::string>(f, "reduced_scene", "");
        const std::string caseDir = Get<std::string>(f, "first_case_dir", "");
        t.message = "case " + std::to_string(firstCase) + " of seed " + std::to_string(seed) + ": " + signature + " (" +
                    std::to_string(Get<std::uint64_t>(f, "cases", 1)) + " case(s))" +
                    (repro.empty() ? "" : "; repro: " + repro);
        std::ostringstream text;
        text << "first case: " << firstCase << " of seed " << seed << " (" << caseDir << "/scene.json)\n";
        if (!reduced.empty())
            text << "reduced scene: " << reduced << " (" << Get<std::uint64_t>(f, "reduced_triangles", 0)
                 << " triangle(s), " << Get<std::uint64_t>(f, "reduced_lights", 0) << " light(s))\n";
        if (!repro.empty()) text << "repro: " << repro << "\n";
        if (f.contains("crash")) text << Get<std::string>(f, "crash", "") << "\n";
        text << FailureText(caseDir, outDir);
        t.text = text.str();
        out.push_back(t);
    }
    return out;
}

std::vector<TestCase> CrosscheckCases(const nlohmann::json& s) {
    std::vector<TestCase> out;
    const std::string kernels = Get<std::string>(s, "kernel_options", "");
    for (const auto& scene : Get<nlohmann::json>(s, "scenes", nlohmann::json::array())) {
        const std::string name = Get<std::string>(scene, "name", "?"), path = Get<std::string>(scene, "path", "");
        const std::string classname = "slr.crosscheck." + name;
        const std::string repro = "slr crosscheck " + path + kernels + " --fuzz-seconds 0";
        const std::string error = Get<std::string>(scene, "error", "");
        if (!error.empty()) {
            TestCase t;
            t.classname = classname;
            t.name = "scene";
            t.outcome = TestCase::Outcome::kError;
            t.type = "bad input";
            t.message = error;
            t.text = path + ": " + error + "\nrepro: " + repro + "\n";
            out.push_back(t);
            continue;
        }
        auto add = [&](const std::string& comparison, const std::string& status, double ms, const std::string& why,
                       const std::string& decider) {
            TestCase t;
            t.classname = classname;
            t.name = comparison;
            t.seconds = ms / 1000;
            if (status.rfind("skipped", 0) == 0 || status.empty()) {
                t.outcome = TestCase::Outcome::kSkipped;
                t.message = status.empty() ? "not compared" : status;
            } else if (status != "pass") {
                t.outcome = TestCase::Outcome::kFailed;
                t.type = comparison;
                t.message = name + ": " + comparison + " failed" + (decider.empty() ? "" : " (" + decider + ")") +
                            "; repro: " + repro;
                t.text = why + "\nscene: " + path + "\nrepro: " + repro + "\n";
            } else {
                t.systemOut = why;
            }
            out.push_back(t);
        };
        for (const auto& target : Get<nlohmann::json>(scene, "targets", nlohmann::json::array()))
            add("simd " + Get<std::string>(target, "target", "?") + " vs reference",
                Get<std::string>(target, "status", ""), Get<double>(target, "ms", 0),
                Get<std::string>(target, "summary", ""), Get<std::string>(target, "decider", ""));
        const auto pov = Get<nlohmann::json>(scene, "povray", nlohmann::json::object());
        const std::string povStatus = Get<std::string>(pov, "status", "");
        add("povray vs reference", povStatus, Get<double>(pov, "ms", 0), Get<std::string>(pov, "summary", ""),
            povStatus == "FAIL" ? std::to_string(Get<std::uint64_t>(pov, "failing", 0)) + " failing px" : "");
        const auto gl = Get<nlohmann::json>(scene, "gl", nlohmann::json::object());
        if (!Get<std::string>(gl, "status", "").empty())
            add("gl coverage vs reference", Get<std::string>(gl, "status", ""), 0, Get<std::string>(gl, "summary", ""),
                Get<std::string>(gl, "status", "") == "FAIL"
                    ? std::to_string(Get<std::uint64_t>(gl, "differing", 0)) + " samples differ"
                    : "");
        const auto masks = Get<nlohmann::json>(scene, "shadow_masks", nlohmann::json::object());
        if (!Get<std::string>(masks, "status", "").empty())
            add("shadows vs povray's rule", Get<std::string>(masks, "status", ""), 0,
                Get<std::string>(masks, "summary", ""), "");
    }
    for (const auto& sec : Get<nlohmann::json>(s, "sections", nlohmann::json::array())) {
        TestCase t;
        t.classname = "slr.crosscheck.campaign";
        t.name = Get<std::string>(sec, "title", "fuzz campaign");
        std::string lines;
        for (const auto& l : Get<nlohmann::json>(sec, "lines", nlohmann::json::array()))
            lines += (l.is_string() ? l.get<std::string>() : l.dump()) + "\n";
        for (const auto& l : Get<nlohmann::json>(sec, "links", nlohmann::json::array()))
            lines += Get<std::string>(l, "text", "") + ": " + Get<std::string>(l, "href", "") + "\n";
        if (!Get<bool>(sec, "passed", false)) {
            t.outcome = TestCase::Outcome::kFailed;
            t.type = "fuzz";
            t.message = t.name + " failed";
            t.text = lines;
        } else {
            t.systemOut = lines;
        }
        out.push_back(t);
    }
    for (const auto& u : Get<nlohmann::json>(s, "unchecked_scenes", nlohmann::json::array())) {
        TestCase t;
        t.classname = "slr.crosscheck.shards";
        t.name = u.is_string() ? u.get<std::string>() : u.dump();
        t.outcome = TestCase::Outcome::kError;
        t.type = "incomplete";
        t.message = "not checked: its shard stopped before it";
        out.push_back(t);
    }
    return out;
}

std::string Hostname() {
    char name[256] = {0};
    if (gethostname(name, sizeof name - 1) != 0) return "unknown";
    return name;
}

}  // namespace

std::string JunitXml(const nlohmann::json& summary, const std::string& outDir) {
    const std::string kind = Get<std::string>(summary, "kind", "");
    if (kind != "fuzz" && kind != "crosscheck") throw InputError("--junit: a summary of kind '" + kind + "'");
    const std::vector<TestCase> cases = kind == "fuzz" ? FuzzCases(summary, outDir) : CrosscheckCases(summary);
    std::size_t failures = 0, errors = 0, skipped = 0;
    double seconds = Get<double>(summary, "seconds", 0);
    double caseSeconds = 0;
    for (const auto& t : cases) {
        failures += t.outcome == TestCase::Outcome::kFailed;
        errors += t.outcome == TestCase::Outcome::kError;
        skipped += t.outcome == TestCase::Outcome::kSkipped;
        caseSeconds += t.seconds;
    }
    if (seconds <= 0) seconds = caseSeconds;
    char stamp[32];
    const std::time_t now = std::time(nullptr);
    std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%S", std::gmtime(&now));
    std::string suite = "slr " + kind;
    if (kind == "fuzz") suite += " seed " + std::to_string(Get<std::uint64_t>(summary, "seed", 0));
    if (summary.contains("merged_from")) suite += " (merged)";
    std::ostringstream x;
    const std::string counts = " tests=\"" + std::to_string(cases.size()) + "\" failures=\"" +
                               std::to_string(failures) + "\" errors=\"" + std::to_string(errors) + "\" skipped=\"" +
                               std::to_string(skipped) + "\" time=\"" + Seconds(seconds) + "\"";
    x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"" << Xml(suite) << "\"" << counts << ">\n"
      << "  <testsuite name=\"" << Xml(suite) << "\"" << counts << " timestamp=\"" << stamp << "\" hostname=\""
      << Xml(Hostname()) << "\">\n    <properties>\n"
      << "      <property name=\"slr_version\" value=\"" << Xml(Get<std::string>(summary, "slr_version", SLR_VERSION))
      << "\"/>\n";
    if (kind == "fuzz")
        x << "      <property name=\"seed\" value=\"" << Get<std::uint64_t>(summary, "seed", 0) << "\"/>\n";
    x << "      <property name=\"shards\" value=\"" << Get<int>(summary, "shards", 1) << "\"/>\n    </properties>\n";
    for (const auto& t : cases) {
        x << "    <testcase classname=\"" << Xml(t.classname) << "\" name=\"" << Xml(t.name) << "\" time=\""
          << Seconds(t.seconds) << "\"";
        if (t.outcome == TestCase::Outcome::kPassed && t.systemOut.empty()) {
            x << "/>\n";
            continue;
        }
        x << ">\n";
        switch (t.outcome) {
            case TestCase::Outcome::kFailed:
            case TestCase::Outcome::kError: {
                const char* tag = t.outcome == TestCase::Outcome::kFailed ? "failure" : "error";
                x << "      <" << tag << " message=\"" << Xml(t.message) << "\" type=\"" << Xml(t.type) << "\">"
                  << Xml(t.text.empty() ? t.message : t.text) << "</" << tag << ">\n";
                break;
            }
            case TestCase::Outcome::kSkipped:
                x << "      <skipped message=\"" << Xml(t.message) << "\"/>\n";
                break;
            case TestCase::Outcome::kPassed:
                break;
        }
        if (!t.systemOut.empty()) x << "      <system-out>" << Xml(t.systemOut) << "</system-out>\n";
        x << "    </testcase>\n";
    }
    x << "  </testsuite>\n</testsuites>\n";
    return x.str();
}

void WriteJunitFile(const nlohmann::json& summary, const std::string& outDir, const std::string& path) {
    const std::string xml = JunitXml(summary, outDir);
    const std::filesystem::path p(path);
    std::error_code ec;
    if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
    const std::string temporary = path + ".tmp";
    {
        std::ofstream out(temporary, std::ios::trunc);
        out << xml;
        out.flush();
        if (!out) throw InputError(path + ": cannot write the JUnit file");
    }
    std::filesystem::rename(temporary, path, ec);
    if (ec) throw InputError(path + ": cannot write the JUnit file (" + ec.message() + ")");
}

}  // namespace slr
