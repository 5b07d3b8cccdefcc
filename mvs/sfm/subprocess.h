// Running an external program (COLMAP) without a shell: the arguments go to
// execvp unchanged, so paths with spaces or quotes need no quoting and cannot
// inject commands. Its stdout and stderr are merged and handed over line by
// line while it runs.
//
//   ProcessResult r = RunProcess({"colmap", "mapper", "--database_path", db.string()},
//                                [](const std::string& line) { SEMREC_LOG_INFO("colmap: {}", line); });
//   if (r.exit_code != 0) throw Error(fmt::format("mapper failed: {}", r.LastLines(3)));
#pragma once

#include <cstddef>
#include <deque>
#include <functional>
#include <string>
#include <vector>

namespace semrec {

struct ProcessResult {
  // The exit status; 128 + N when killed by signal N; 127 when the program
  // could not be started (then `start_error` says why).
  int exit_code = 0;
  std::string start_error;
  // The last output lines (at most RunProcess's `keep_lines`), oldest first.
  std::deque<std::string> tail;
  // The last `n` non-empty lines of `tail`, joined with " | ".
  std::string LastLines(std::size_t n) const;
};

// Runs argv[0] (looked up in PATH when it has no '/') with argv[1..], stdin
// closed, and calls `on_line` for every non-blank output line (without its newline;
// '\r' ends a line too) from the calling thread. Waits for it to exit. Never throws
// for the child's failures: they are in the result. Throws Error only when the
// pipe or spawn machinery itself fails.
ProcessResult RunProcess(const std::vector<std::string>& argv,
                         const std::function<void(const std::string& line)>& on_line,
                         std::size_t keep_lines = 40);

}  // namespace semrec
