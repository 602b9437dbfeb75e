#pragma once
//! \file cli.hpp  Command-line entry point of the stratadem program.
namespace stratadem {
//! Parses the subcommand and runs it; returns the process exit status.
int cli_main(int argc, char** argv);
}  // namespace stratadem
