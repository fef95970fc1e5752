#pragma once
// The commands of `gamma`, one record each, kept by its family's *_commands.cpp next to the
// function that runs it: its name, its line in `gamma --help`, whether it splits its work
// over data-parallel ranks, and the config it reads (for `gamma config resolve` and the
// reference, docs/configs.md). The dispatcher, `--help`, the config reference and resolve,
// and the WORLD_SIZE check all read this list: a command's name is written once.
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace gm::cli {

// The config a command reads.
struct ConfigSpec {
  std::string folder() const { return example.substr(0, example.find('/')); }
  // A shipped config under configs/ (the reference reads it); the command's configs are
  // the files of its folder whose names start with `prefix` (`config resolve` guesses).
  std::string example, prefix;
  std::function<std::string(const std::string& path)> resolve;  // load with every check, emit
  std::string option = "--config";                              // how the command is given the file
};

struct Command {
  std::string name;  // e.g. train predictor
  std::string help;  // its line in `gamma --help`
  int (*run)(int argc, char** argv) = nullptr;
  bool data_parallel = false;  // splits its work over WORLD_SIZE ranks (--nproc)
  std::optional<ConfigSpec> config;
};

// Every command, family by family (body, data, train, infer, scene, models, view, config).
const std::vector<Command>& commands();
// The command called `name`, or null.
const Command* findCommand(const std::string& name);

// A ConfigSpec::resolve from a loader whose config has a toYaml overload.
template <typename Load>
std::function<std::string(const std::string&)> resolveWith(Load load) {
  return [load](const std::string& path) { return toYaml(load(path)); };
}

// The families (each defined in its *_commands.cpp).
std::vector<Command> bodyCommands();
std::vector<Command> dataCommands();
std::vector<Command> trainCommands();
std::vector<Command> inferCommands();
std::vector<Command> sceneCommands();
std::vector<Command> modelsCommands();
std::vector<Command> viewCommands();
std::vector<Command> configCommands();

}  // namespace gm::cli
