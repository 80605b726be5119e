// `tribomc summary FILE.h5 [--json] [--all] [--top OUTPUT [N]]`: the statistics stored in a result file (DESIGN.md
// "/summary", "/sensitivity"), as tables (summary_text.cpp), or one JSON object with --json. Serial HDF5, no MPI.
#include <memory>
#include <string>
#include <vector>

#include "summary_data.hpp"
#include "summary_top.hpp"
#include "tribomc/cli/command.hpp"
#include "tribomc/io/h5.hpp"
#include "tribomc/model/errors.hpp"

namespace {

using namespace tribomc::cli::summary;

tribomc::cli::Registrar reg(40, [](CLI::App& app) {
    auto path = std::make_shared<std::string>();
    auto json = std::make_shared<bool>(false);
    auto units = std::make_shared<std::string>("auto");
    auto top = std::make_shared<std::vector<std::string>>();
    auto all = std::make_shared<bool>(false);
    CLI::App* sub = app.add_subcommand("summary", "Print the statistics and rankings stored in a result file");
    sub->add_option("FILE", *path, "Result file of tribomc run (HDF5)")->required();
    sub->add_flag("--json", *json, "One JSON object on stdout instead of tables");
    sub->add_option("--units", *units,
                    "physical: pressure in Pa, temperature rise in K, wear in m, time in s (the default for a scene with "
                    "[physical]), or dimensionless (the default otherwise)")
        ->check(CLI::IsMember({"auto", "dimensionless", "physical"}));
    sub->add_option("--top", *top,
                    "OUTPUT [N]: only the N samples (default 10) with the largest OUTPUT, with their inputs; indices "
                    "0-based as solve --sample takes them")
        ->expected(1, 2);
    sub->add_flag("--all", *all,
                  "Every table: also the statistics given each class, each output's sensitivity estimates with their "
                  "intervals, and the solver work (cost)");
    sub->callback([path, json, units, top, all] {
        if (!top->empty()) {
            const bool physical = *units == "physical" || (*units == "auto" && is_physical_file(*path));
            tribomc::cli::print_top(*path, *top, *json, physical);
            tribomc::cli::set_exit_code(tribomc::cli::kOk);
            return;
        }
        Summary s;
        try {
            s = load(*path);
        } catch (const tribomc::io::H5Error& e) {  // a damaged or foreign HDF5 file is bad input
            throw tribomc::ConfigError("FILE", *path, "a result file of tribomc run", e.what());
        }
        if (*units == "physical" || (*units == "auto" && is_physical(s))) to_physical_units(s);
        bound_fraction_intervals(s);
        if (*json) print_json(s, *all);
        else print_tables(s, *all);
        tribomc::cli::set_exit_code(tribomc::cli::kOk);
    });
});

}  // namespace
