// `gamma config reference`: the configuration reference (docs/configs.md) on stdout.
// `gamma config resolve FILE`: a config checked and printed with every default filled in.
#include <cstdio>
#include <cxxopts.hpp>
#include <iostream>

#include "cli/commands.h"
#include "cli/config_reference.h"
#include "cli/registry.h"
#include "core/error.h"

namespace gm::cli {

int configReferenceCmd(int argc, char** argv) {
  cxxopts::Options o("gamma config reference",
                     "Print the configuration reference (every key of every command's config, "
                     "what it expects and its default) as Markdown: docs/configs.md.");
  o.add_options()("configs", "the source tree's configs/ folder (example files)",
                  cxxopts::value<std::string>()->default_value("configs"))("h,help", "show help");
  auto r = o.parse(argc, argv);
  if (r.count("help")) {
    std::cout << o.help() << "\n";
    return 0;
  }
  std::cout << configReferenceMarkdown(r["configs"].as<std::string>());
  return 0;
}

int configResolveCmd(int argc, char** argv) {
  std::string names;
  for (const auto& n : configCommandNames()) names += (names.empty() ? "" : ", ") + n;
  cxxopts::Options o("gamma config resolve",
                     "Read a config with its command's loader (every key, type, range and "
                     "cross-field check; files it names are checked only when a run opens "
                     "them) and print the resolved config (defaults filled in, paths "
                     "resolved) as the run writes it next to its outputs.");
  o.add_options()("config", "YAML config", cxxopts::value<std::string>())(
      "command", "whose config it is: " + names + " (default: guessed from its folder and name)",
      cxxopts::value<std::string>()->default_value(""))("h,help", "show help");
  o.parse_positional({"config"});
  o.positional_help("FILE");
  auto r = o.parse(argc, argv);
  if (r.count("help")) {
    std::cout << o.help() << "\n";
    return 0;
  }
  if (!r.count("config")) throw CheckError("FILE (a YAML config) is required");
  const std::string path = r["config"].as<std::string>();
  std::string command = r["command"].as<std::string>();
  if (command.empty()) command = guessConfigCommand(path);
  if (command.empty())
    throw ConfigError(path +
                      ": cannot tell whose config this is from its folder and name; give "
                      "--command (one of " +
                      names + ")");
  std::cout << resolveConfigYaml(command, path);
  return 0;
}

std::vector<Command> configCommands() {
  return {
      {"config reference",
       "print every config key, what it expects and its default (docs/configs.md)",
       configReferenceCmd, false, std::nullopt},
      {"config resolve", "check a config and print it resolved, as a run records it",
       configResolveCmd, false, std::nullopt},
  };
}

}  // namespace gm::cli
