// The `galio` command line: one subcommand per job.
#include <iostream>

#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"galio: GPS-aided LiDAR-inertial state estimation and map building"};
  app.require_subcommand(1);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
