#include "cli/commands.h"

namespace reinit::cli {
void add_sweep(CLI::App&) {}
void add_merge(CLI::App&) {}
}  // namespace reinit::cli
