// `gamma config reference`: the configuration reference (docs/configs.md) on stdout.
#include <cstdio>
#include <cxxopts.hpp>
#include <iostream>

#include "cli/commands.h"
#include "core/config_reference.h"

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

}  // namespace gm::cli
