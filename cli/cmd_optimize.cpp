#include "cli/commands.h"

namespace reinit::cli {
void add_optimize(CLI::App&) {}
}  // namespace reinit::cli
