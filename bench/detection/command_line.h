#pragma once
// The detection benchmarks' command lines: parse, and print the options on --help.

#include <boost/program_options.hpp>

#include <iostream>

namespace volchange::bench {

/// Parses \p argv into \p vm; false (after printing \p desc) when --help was asked for.
inline bool parseCommandLine(int argc, char** argv, const boost::program_options::options_description& desc,
                             boost::program_options::variables_map& vm) {
  boost::program_options::store(boost::program_options::parse_command_line(argc, argv, desc), vm);
  boost::program_options::notify(vm);
  if (!vm.count("help")) return true;
  std::cout << desc << "\n";
  return false;
}

}  // namespace volchange::bench
