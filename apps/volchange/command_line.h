#pragma once
// The subcommand registry and the option parsing every subcommand shares.

#include <boost/program_options.hpp>

#include <functional>
#include <string>
#include <vector>

namespace volchange::cli {

namespace po = boost::program_options;

struct Command {
  std::string name;
  std::string summary;  ///< one line for `volchange --help`
  std::function<int(const std::vector<std::string>& args)> run;
};

/// Called at static-initialisation time by VOLCHANGE_COMMAND; returns true so it can initialise a bool.
bool registerCommand(Command command);
/// Every registered command, sorted by name.
std::vector<Command> commands();

/// A positional argument: name as shown in the usage line, and how many (-1: any number, at least one).
struct Positional {
  std::string name;
  int count = 1;
};

/// Parses \p args (without the program and command names). Adds --help and --quiet to \p options.
/// Returns false when --help was given (the help is printed: the command returns 0).
/// Throws po::error on unknown options or missing/extra arguments.
bool parse(const std::string& command, const std::string& description, po::options_description options,
           const std::vector<Positional>& positionals, const std::vector<std::string>& args,
           po::variables_map& vm);

/// Runs \p body, turning volchange::Error into "volchange COMMAND: error: ..." and exit 1, and option
/// errors into the same with a pointer to --help and exit 2.
int guarded(const std::string& command, const std::function<int()>& body);

/// True when --quiet was not given.
bool showProgress(const po::variables_map& vm);

}  // namespace volchange::cli

#define VOLCHANGE_CONCAT_INNER(a, b) a##b
#define VOLCHANGE_CONCAT(a, b) VOLCHANGE_CONCAT_INNER(a, b)
/// Registers a subcommand: VOLCHANGE_COMMAND("info", "print what a cloud file holds", runInfo);
#define VOLCHANGE_COMMAND(name, summary, fn)                                           \
  static const bool VOLCHANGE_CONCAT(volchange_command_registered_, __LINE__) =        \
      ::volchange::cli::registerCommand({name, summary, fn})
