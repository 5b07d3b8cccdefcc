// A stand-in `colmap` executable for tests: a shell script that answers the
// four steps ColmapRunner runs, logs each invocation and fails on demand.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "tests/support/test_support.h"

namespace semrec::testing {

struct FakeColmap {
  std::filesystem::path script;       // the executable
  std::filesystem::path calls;        // one line per invocation: the subcommand
  std::filesystem::path model;        // the model the fake mapper "reconstructs"
  std::vector<std::string> Calls() const;
};

// Writes `dir`/colmap. `fail_step` (a COLMAP subcommand or "") exits 1 after
// printing `error_line` to stderr; the mapper copies `model` (a COLMAP model
// folder the test writes) to <output_path>/0; the undistorter copies the input
// model and the images.
FakeColmap WriteFakeColmap(const std::filesystem::path& dir, const std::string& fail_step = "",
                           const std::string& error_line = "");

inline std::vector<std::string> FakeColmap::Calls() const {
  std::vector<std::string> out;
  std::ifstream in(calls);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

inline FakeColmap WriteFakeColmap(const std::filesystem::path& dir, const std::string& fail_step,
                                  const std::string& error_line) {
  namespace fs = std::filesystem;
  FakeColmap f;
  f.script = dir / "colmap";
  f.calls = dir / "calls.txt";
  f.model = dir / "fake_model";
  const std::string script = fmt::format(R"SH(#!/bin/sh
cmd="$1"; shift
echo "$cmd" >> '{calls}'
get() {{ key="$1"; shift; while [ $# -gt 0 ]; do [ "$1" = "$key" ] && {{ echo "$2"; return; }}; shift; done; }}
if [ "$cmd" = '{fail}' ]; then
  echo "Some progress line [1/3]"
  echo '{error}' >&2
  exit 1
fi
case "$cmd" in
  feature_extractor) echo "Processed file [1/3]"; : > "$(get --database_path "$@")" ;;
  sequential_matcher|exhaustive_matcher) echo "Matching block [1/1, 1/1]" ;;
  mapper) out="$(get --output_path "$@")"; echo "Registering image #1 (1)"; cp -r '{model}' "$out/0" ;;
  image_undistorter)
    out="$(get --output_path "$@")"
    mkdir -p "$out/sparse" "$out/images"
    cp "$(get --input_path "$@")"/* "$out/sparse/"
    cp "$(get --image_path "$@")"/* "$out/images/" ;;
  *) echo "unknown command $cmd" >&2; exit 2 ;;
esac
)SH",
                                         fmt::arg("calls", f.calls.string()), fmt::arg("fail", fail_step),
                                         fmt::arg("error", error_line), fmt::arg("model", f.model.string()));
  WriteBytes(f.script, script);
  fs::permissions(f.script, fs::perms::owner_all, fs::perm_options::add);
  return f;
}


}  // namespace semrec::testing
