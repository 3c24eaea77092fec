#include "cli/commands.h"

namespace reinit::cli {
void add_more(CLI::App&) {}
}  // namespace reinit::cli
