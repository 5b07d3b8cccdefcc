// Fuzzes the JSON config reader (`semrec --config FILE`) through CLI11, as
// apps/main.cc wires it, on a small app with the same kinds of options (int,
// checked string, flag, vector, a subcommand). CLI::ParseError is the
// documented failure (main prints it); anything else is a finding. A parsed
// config is also written back (`--write-config`).
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/json_config.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace semrec;
  const auto path = fuzz::WriteInput("config.json", data, size);

  CLI::App app{"fuzz", "semrec"};
  app.require_subcommand(0, 1);
  app.config_formatter(std::make_shared<app::JsonConfig>());
  app.set_config("--config");
  app.allow_config_extras(CLI::config_extras_mode::error);
  int threads = 0;
  std::string log_level = "info";
  app.add_option("--threads", threads)->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--log-level", log_level)
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  CLI::App* sub = app.add_subcommand("reconstruct");
  std::string dataset;
  double voxel_size_m = 0.1;
  bool resume = false;
  std::vector<int> grid;
  sub->add_option("--dataset", dataset);
  sub->add_option("--voxel-size-m", voxel_size_m)->capture_default_str();
  sub->add_flag("--resume", resume);
  sub->add_option("--grid", grid)->expected(3);

  const std::string config_path = path.string();
  std::vector<const char*> argv = {"fuzz", "--config", config_path.c_str()};
  try {
    app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
    (void)app.config_to_str(true, false);
  } catch (const CLI::Error&) {
    // Documented: main prints CLI11's message and exits non-zero.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: untyped exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}
