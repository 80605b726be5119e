// tribomc: the command line (thin). Subcommands live in cmd_*.cpp and register themselves.
#include <gsl/gsl_errno.h>

#include <algorithm>
#include <cstdlib>
#include <string>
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
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // One line, like every other bad input: what CLI11 found, and where to look.
        std::string msg = e.what();
        for (char& c : msg)
            if (c == '\n' || c == '\r') c = ' ';
        while (!msg.empty() && msg.back() == ' ') msg.pop_back();
        // Under mpirun every rank parses the same arguments: let only the first one say so.
        const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
        if (!rank) rank = std::getenv("PMIX_RANK");
        if (!rank || std::string(rank) == "0")
            std::fprintf(stderr, "error: %s (allowed: see tribomc %s --help)\n", msg.c_str(),
                         app.get_subcommands().empty() ? "" : app.get_subcommands().front()->get_name().c_str());
        return kBadInput;
    } catch (const tribomc::ConfigError& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return kBadInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return kOther;
    }
    return g_exit;
}
