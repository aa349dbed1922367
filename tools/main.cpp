// emvlio: the command-line entry. Dispatches to a subcommand and is the boundary where
// errors become messages and exit codes (0 ok, 1 failure, 2 usage).
#include <algorithm>
#include <exception>
#include <iostream>

#include "estimator/io/config.hpp"
#include "tools/args.hpp"
#include "tools/commands.hpp"

namespace {

void print_help() {
  std::cout << "usage: emvlio <command> [options]\n\n"
               "EMV-LIO: multiple-vision-aided LiDAR-inertial odometry.\n\ncommands:\n";
  std::size_t width = 0;  // the longest name and two spaces, so that no name runs into its summary
  for (const auto& c : emvlio::tools::subcommands()) width = std::max(width, std::string(c.name).size() + 2);
  for (const auto& c : emvlio::tools::subcommands()) {
    std::string name = c.name;
    name.resize(width, ' ');
    std::cout << "  " << name << c.summary << "\n";
  }
  std::cout << "\n'emvlio <command> --help' shows the options of a command.\n";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace emvlio::tools;
  const Args all(argv + 1, argv + argc);
  if (all.empty() || all[0] == "--help" || all[0] == "-h" || all[0] == "help") {
    print_help();
    return all.empty() ? 2 : 0;
  }
  for (const auto& c : subcommands()) {
    if (all[0] != c.name) continue;
    try {
      return c.run(Args(all.begin() + 1, all.end()));
    } catch (const UsageError& e) {
      std::cerr << "emvlio " << c.name << ": " << e.what() << "\n"
                << "see 'emvlio " << c.name << " --help'\n";
      return 2;
    } catch (const emvlio::io::ConfigError& e) {
      std::cerr << "emvlio " << c.name << ": config error: " << e.what() << "\n";
      return 1;
    } catch (const std::exception& e) {
      std::cerr << "emvlio " << c.name << ": error: " << e.what() << "\n";
      return 1;
    }
  }
  std::cerr << "emvlio: unknown command '" << all[0] << "'\n";
  print_help();
  return 2;
}
