// The stratadem command: `stratadem run SCENE.toml ...` and the other subcommands (see --help).
#include "experiments/commands/cli.hpp"

int main(int argc, char** argv)
{
    return stratadem::cli_main(argc, argv);
}
