#include "command_line.h"

#include <volchange/common/error.h>

#include <algorithm>
#include <iostream>
#include <map>

namespace volchange::cli {

namespace {
std::map<std::string, Command>& registry() {
  static std::map<std::string, Command> r;
  return r;
}

std::string usageLine(const std::string& command, const std::vector<Positional>& positionals) {
  std::string s = "usage: volchange " + command;
  for (const auto& p : positionals) s += " " + p.name + (p.count < 0 ? " [" + p.name + " ...]" : "");
  return s + " [options]";
}
}  // namespace

bool registerCommand(Command command) {
  registry()[command.name] = std::move(command);
  return true;
}

std::vector<Command> commands() {
  std::vector<Command> out;
  for (const auto& [name, c] : registry()) out.push_back(c);
  return out;
}

bool parse(const std::string& command, const std::string& description, po::options_description options,
           const std::vector<Positional>& positionals, const std::vector<std::string>& args,
           po::variables_map& vm) {
  options.add_options()("help,h", "show this help")("quiet,q", "no progress on stderr");
  po::options_description hidden;
  po::positional_options_description pos;
  for (const auto& p : positionals) {
    if (p.count < 0)
      hidden.add_options()(p.name.c_str(), po::value<std::vector<std::string>>()->multitoken());
    else
      hidden.add_options()(p.name.c_str(), po::value<std::string>());
    pos.add(p.name.c_str(), p.count);
  }
  po::options_description all;
  all.add(options).add(hidden);
  po::store(po::command_line_parser(args).options(all).positional(pos).run(), vm);
  if (vm.count("help")) {
    std::cout << usageLine(command, positionals) << "\n\n" << description << "\n\n" << options << "\n";
    return false;
  }
  for (const auto& p : positionals)
    if (!vm.count(p.name)) throw po::error("missing argument " + p.name);
  po::notify(vm);
  return true;
}

int guarded(const std::string& command, const std::function<int()>& body) {
  try {
    return body();
  } catch (const po::error& e) {
    std::cerr << "volchange " << command << ": error: " << e.what() << " (see volchange " << command
              << " --help)\n";
    return 2;
  } catch (const Error& e) {
    std::cerr << "volchange " << command << ": error: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "volchange " << command << ": error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "volchange " << command << ": error: " << e.what() << "\n";
    return 1;
  }
}

bool showProgress(const po::variables_map& vm) { return !vm.count("quiet"); }

}  // namespace volchange::cli
