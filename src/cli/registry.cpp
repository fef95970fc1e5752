#include "cli/registry.h"

namespace gm::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> all = [] {
    std::vector<Command> c;
    for (auto family : {bodyCommands, dataCommands, trainCommands, inferCommands, sceneCommands,
                        modelsCommands, viewCommands, configCommands})
      for (auto& cmd : family()) c.push_back(std::move(cmd));
    return c;
  }();
  return all;
}

const Command* findCommand(const std::string& name) {
  for (const auto& c : commands())
    if (c.name == name) return &c;
  return nullptr;
}

}  // namespace gm::cli
