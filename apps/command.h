// The subcommands of the `semrec` binary. Each Add*Command adds a CLI11
// subcommand whose options bind to an options struct and registers the
// function that runs it; main() parses, writes --write-config, then runs the
// chosen command. Commands are thin: the work lives in the stage libraries.
#pragma once

#include <functional>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

namespace semrec::app {

class Commands {
 public:
  void Add(CLI::App* subcommand, std::function<void()> run) {
    entries_.emplace_back(subcommand, std::move(run));
  }
  // Runs the subcommand the user chose; false when none was chosen.
  bool RunParsed() const {
    for (const auto& [sub, run] : entries_) {
      if (sub->parsed()) {
        run();
        return true;
      }
    }
    return false;
  }

 private:
  std::vector<std::pair<CLI::App*, std::function<void()>>> entries_;
};

void AddInfoCommand(CLI::App& app, Commands& commands);
void AddConvertCommand(CLI::App& app, Commands& commands);
void AddMeshCommand(CLI::App& app, Commands& commands);
void AddSynthCommand(CLI::App& app, Commands& commands);
void AddEvalCommand(CLI::App& app, Commands& commands);
void AddReconstructCommand(CLI::App& app, Commands& commands);
void AddDemoCommand(CLI::App& app, Commands& commands);
void AddBenchCommand(CLI::App& app, Commands& commands);
void AddTrainPriorCommand(CLI::App& app, Commands& commands);
void AddShowPriorCommand(CLI::App& app, Commands& commands);
void AddStereoCommand(CLI::App& app, Commands& commands);
void AddScoresCommand(CLI::App& app, Commands& commands);

}  // namespace semrec::app
