// Subcommand registry: each src/cli/cmd_*.cpp registers one subcommand, so commands can be
// added without editing a central file. Exit codes (DESIGN.md): 0 success; 2 bad input;
// 3 run finished but some samples failed; 1 other errors.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace tribomc::cli {

enum ExitCode { kOk = 0, kOther = 1, kBadInput = 2, kSamplesFailed = 3 };

/// `setup` adds the subcommand to the app and its callback. The callback reports its exit code
/// with set_exit_code(); a thrown ConfigError becomes exit 2 with its one-line message.
struct Registrar {
    Registrar(int order, std::function<void(CLI::App&)> setup);
};

void set_exit_code(int code);

}  // namespace tribomc::cli
