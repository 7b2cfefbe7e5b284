// volchange: the command-line front end. Each subcommand lives in its own cmd_*.cpp.

#include "command_line.h"

#include <iostream>

namespace {
void printHelp() {
  std::cout << "usage: volchange COMMAND [arguments] [options]\n\n"
               "Volumetric change detection between repeated 3D surveys.\n\ncommands:\n";
  for (const auto& c : volchange::cli::commands()) {
    std::cout << "  " << c.name << std::string(c.name.size() < 12 ? 12 - c.name.size() : 1, ' ') << c.summary
              << "\n";
  }
  std::cout << "\n`volchange COMMAND --help` describes each command.\n";
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    printHelp();
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    printHelp();
    return 0;
  }
  if (name == "--version") {
    std::cout << "volchange " << VOLCHANGE_VERSION << "\n";
    return 0;
  }
  for (const auto& c : volchange::cli::commands()) {
    if (c.name == name) return c.run(std::vector<std::string>(argv + 2, argv + argc));
  }
  std::cerr << "volchange: unknown command '" << name << "' (see volchange --help)\n";
  return 2;
}
