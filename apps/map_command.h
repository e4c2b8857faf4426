// `galio map`: what a saved map holds (`info`) and its dense map in another file (`export`).
#pragma once

#include <CLI/CLI.hpp>

namespace galio {

void AddMapCommand(CLI::App* app);

}  // namespace galio
