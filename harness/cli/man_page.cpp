// SPDX-License-Identifier: MIT
#include "harness/cli/man_page.h"

#include <sstream>

#include <CLI/CLI.hpp>

namespace slr {
namespace {

// roff text: backslashes escaped, hyphens as minus signs (so that options can be searched and
// copied), and a line never starting with a control character.
std::string Roff(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '\\')
            out += "\\e";
        else if (c == '-')
            out += "\\-";
        else
            out += c;
        if (c == '\n') out += "\\&";
    }
    return (!out.empty() && (out[0] == '.' || out[0] == '\'')) ? "\\&" + out : out;
}

void Options(std::ostringstream& m, const CLI::App& cmd) {
    for (const CLI::Option* opt : cmd.get_options()) {
        const std::string type = opt->get_type_size() > 0 ? opt->get_type_name() : "";
        m << ".TP\n";
        if (opt->get_positional() && opt->get_lnames().empty() && opt->get_snames().empty())
            m << "\\fI" << Roff(opt->get_name(true)) << "\\fR" << (opt->get_expected_max() > 1 ? " ..." : "");
        else
            m << "\\fB" << Roff(opt->get_name(false, true)) << "\\fR"
              << (type.empty() ? "" : " \\fI" + Roff(type) + "\\fR");
        m << (opt->get_required() ? " (required)" : "") << "\n" << Roff(opt->get_description()) << "\n";
    }
}

}  // namespace

std::string ManPage(const CLI::App& app, const std::string& versionLine) {
    std::ostringstream m;
    m << ".TH SLR 1 \"\" \"" << Roff(versionLine) << "\" \"User Commands\"\n"
      << ".SH NAME\nslr \\- " << Roff(app.get_description().substr(app.get_description().find(':') + 2)) << "\n"
      << ".SH SYNOPSIS\n.B slr\n\\fISUBCOMMAND\\fR [\\fIOPTIONS\\fR]\n.br\n.B slr help\n[\\fISUBCOMMAND\\fR]\n"
      << ".br\n.B slr \\-\\-version\n"
      << ".SH DESCRIPTION\nslr renders scenes with a scalar double-precision reference renderer, with its\n"
         "float32 SIMD renderer on every target the CPU runs (and on span kernels loaded from\n"
         "libraries of its C ABI, slr/kernel_abi.h) and with POV-Ray, and compares them: coverage\n"
         "and depth outcomes exactly, colours within an error budget derived per sample from the\n"
         "kernel's float32 operations. Its fuzzer checks seeded random scenes through every oracle\n"
         "and reduces a failing case to a small scene file with a one-line repro.\n"
      << ".SH COMMANDS\n";
    for (const CLI::App* cmd : app.get_subcommands([](const CLI::App*) { return true; })) {
        m << ".SS \"slr " << Roff(cmd->get_name()) << "\"\n" << Roff(cmd->get_description()) << "\n";
        Options(m, *cmd);
    }
    m << ".SH \"EXIT STATUS\"\n.TP\n0\nevery comparison passed\n.TP\n1\na comparison failed (a failing case, "
         "scene or shard)\n.TP\n2\nbad input or usage (one line on standard error names what is wrong), or a "
         "merge with a shard missing\n"
      << ".SH FILES\n.TP\n\\fIshare/slr/scenes/\\fR\nthe bundled scene suite, cross-checked by \\fBslr crosscheck\\fR "
         "without scene arguments\n.TP\n\\fIinclude/slr/kernel_abi.h\\fR\nthe span-kernel ABI\n.TP\n"
         "\\fIlib/cmake/slr/\\fR\nthe CMake package: find_package(slr) gives slr::kernel_abi, slr::slr and "
         "slr_add_kernel_test()\n"
      << ".SH \"SEE ALSO\"\n\\fBpovray\\fR(1)\n";
    return m.str();
}

}  // namespace slr
