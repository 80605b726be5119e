// tribomc: the command line (thin). Subcommands live in cmd_*.cpp and register themselves.
#include <gsl/gsl_errno.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <vector>

#include "tribomc/cli/command.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/version.hpp"

namespace tribomc::cli {

namespace {
struct Entry {
    int order;
    std::function<void(CLI::App&)> setup;
};
std::vector<Entry>& registry() {
    static std::vector<Entry> r;
    return r;
}
int g_exit = kOk;
}  // namespace

Registrar::Registrar(int order, std::function<void(CLI::App&)> setup) {
    registry().push_back({order, std::move(setup)});
}

void set_exit_code(int code) { g_exit = code; }

}  // namespace tribomc::cli

int main(int argc, char** argv) {
    using namespace tribomc::cli;
    gsl_set_error_handler_off();  // GSL aborts by default; every status is checked instead
    CLI::App app{"tribomc: Monte Carlo ensembles of a bush on a rotating thermoelastic shaft"};
    app.set_version_flag("--version", std::string(tribomc::kVersion) + " (" + tribomc::kGitCommit + ")");
    app.require_subcommand(1);
    auto& r = registry();
    std::sort(r.begin(), r.end(), [](const Entry& a, const Entry& b) { return a.order < b.order; });
    for (auto& e : r) e.setup(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : kBadInput;
    } catch (const tribomc::ConfigError& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return kBadInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return kOther;
    }
    return g_exit;
}
