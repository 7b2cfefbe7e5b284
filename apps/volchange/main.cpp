// volchange: the command-line front end. Each subcommand lives in its own cmd_*.cpp.
//
// Built twice (apps/CMakeLists.txt): volchange-full holds every command; volchange, with
// VOLCHANGE_FORWARD_TO, holds those that need no PCL registration nor image codecs and executes
// volchange-full (beside it) for the others, so that `volchange detect` does not pay for loading them.

#include "command_line.h"

#include <malloc.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#ifdef VOLCHANGE_FORWARD_TO
#include <unistd.h>

#include <filesystem>
#endif

namespace {

struct Listed {
  std::string name, summary;
};

#ifdef VOLCHANGE_FORWARD_TO
/// The commands of VOLCHANGE_FORWARD_TO, from their VOLCHANGE_COMMAND lines (generated at build time).
const Listed kForwarded[] = {
#include "forwarded_commands.inc"
};

/// Replaces this process with VOLCHANGE_FORWARD_TO, in this executable's folder (on the PATH when that
/// folder is unknown), on the same arguments.
int forward(char** argv) {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string program = (ec ? std::filesystem::path(argv[0]) : self).parent_path() / VOLCHANGE_FORWARD_TO;
  argv[0] = const_cast<char*>(program.c_str());
  execvp(program.c_str(), argv);
  std::cerr << "volchange: cannot run " << program << " (which holds '" << argv[1] << "'): " << std::strerror(errno)
            << "\n";
  return 1;
}
#endif

/// A run allocates and frees buffers of megabytes many times (points, voxel keys, sort scratch). By default
/// glibc maps the large ones on their own and gives them back on free, and trims the heap's top at 128 kB,
/// so the next buffer of the size faults its pages in anew: 40,000 page faults for a 500,000-point pair.
/// Kept in the heap (mapped alone only above 32 MB, the top trimmed above 256 MB): 26,000, ~15% less CPU.
/// The peak stays what the run needs at once; what is freed is reused, not returned, until exit.
void keepLargeBuffersForReuse() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

std::vector<Listed> listedCommands() {
  std::vector<Listed> out;
  for (const auto& c : volchange::cli::commands()) out.push_back({c.name, c.summary});
#ifdef VOLCHANGE_FORWARD_TO
  for (const auto& f : kForwarded)
    if (std::none_of(out.begin(), out.end(), [&](const Listed& l) { return l.name == f.name; })) out.push_back(f);
  std::sort(out.begin(), out.end(), [](const Listed& a, const Listed& b) { return a.name < b.name; });
#endif
  return out;
}

void printHelp() {
  std::cout << "usage: volchange COMMAND [arguments] [options]\n\n"
               "Volumetric change detection between repeated 3D surveys.\n\ncommands:\n";
  for (const auto& c : listedCommands()) {
    std::cout << "  " << c.name << std::string(c.name.size() < 12 ? 12 - c.name.size() : 1, ' ') << c.summary
              << "\n";
  }
  std::cout << "\n`volchange COMMAND --help` describes each command.\n";
}

}  // namespace

int main(int argc, char** argv) {
  keepLargeBuffersForReuse();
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
#ifdef VOLCHANGE_FORWARD_TO
  for (const auto& f : kForwarded)
    if (f.name == name) return forward(argv);
#endif
  std::cerr << "volchange: unknown command '" << name << "' (see volchange --help)\n";
  return 2;
}
