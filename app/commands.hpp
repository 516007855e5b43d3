#pragma once
/// The subcommands of the amlfc command line, each registered on the root CLI11 app. A command
/// reports bad input by throwing (io::InputError, fis::FisError); main() prints the message and
/// exits with code 2.

#include <CLI/CLI.hpp>

namespace amlfc::app {

void add_fis_commands(CLI::App& root);
void add_demo_command(CLI::App& root);
void add_run_command(CLI::App& root);
void add_compare_command(CLI::App& root);
void add_tune_command(CLI::App& root);
void add_design_command(CLI::App& root);
void add_faults_command(CLI::App& root);
void add_sweep_command(CLI::App& root);
void add_pil_command(CLI::App& root);
void add_report_command(CLI::App& root);

} // namespace amlfc::app
