// semrec: one binary, one subcommand per job. Parsing and dispatch only; every
// command's work lives in the stage libraries. Errors end the program with a
// one-line reason on stderr and exit status 1 (2 for bad command lines).
#include <csignal>
#include <cstdio>
#include <exception>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include "apps/command.h"
#include "apps/json_config.h"
#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/core/log.h"
#include "engine/version.h"

int main(int argc, char** argv) {
  CLI::App app{"semrec " SEMREC_VERSION
               " - volumetric semantic 3D reconstruction with learned Wulff-shape priors",
               "semrec"};
  app.require_subcommand(0, 1);
  app.config_formatter(std::make_shared<semrec::app::JsonConfig>());
  app.set_config("--config", "", "Read options from a JSON file (keys = long option names)");
  app.allow_config_extras(CLI::config_extras_mode::error);  // a misspelt key is an error

  int threads = 0;
  std::string log_level = "info";
  std::string write_config;
  app.add_option("--threads", threads, "Worker threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  app.add_option("--write-config", write_config,
                 "Write the effective options (defaults included) as JSON to FILE, then run");
  app.set_version_flag("--version", std::string("semrec ") + SEMREC_VERSION);

  semrec::app::Commands commands;
  semrec::app::AddInfoCommand(app, commands);
  semrec::app::AddConvertCommand(app, commands);
  semrec::app::AddMeshCommand(app, commands);
  semrec::app::AddSynthCommand(app, commands);
  semrec::app::AddEvalCommand(app, commands);
  semrec::app::AddReconstructCommand(app, commands);
  semrec::app::AddDemoCommand(app, commands);
  semrec::app::AddBenchCommand(app, commands);
  semrec::app::AddTrainPriorCommand(app, commands);
  semrec::app::AddShowPriorCommand(app, commands);
  semrec::app::AddStereoCommand(app, commands);
  semrec::app::AddScoresCommand(app, commands);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    semrec::SetLogLevel(log_level);
    std::optional<tbb::global_control> thread_limit;
    if (threads > 0)
      thread_limit.emplace(tbb::global_control::max_allowed_parallelism,
                           static_cast<size_t>(threads));
    if (!write_config.empty())
      semrec::WriteTextFileAtomically(write_config, app.config_to_str(true, false));
    if (!commands.RunParsed()) {
      if (write_config.empty()) std::fputs(app.help().c_str(), stdout);
      return 0;
    }
    return 0;
  } catch (const semrec::Error& e) {
    std::fprintf(stderr, "semrec: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "semrec: internal error: %s\n", e.what());
    return 1;
  }
}
