// Test support: run the command-line tool through the shell, as a user would,
// in a fresh mkdtemp directory that is its working directory (relative
// --output names land there, never in the source tree or a system path), with
// `input` on standard input; returns the exit code and what it wrote.  The
// directory is removed afterwards.  Built on hardening/process.hpp (TempDir,
// slurp_file); ALHAZEN_CLI_PATH is the tool's path, set by CMake.
// Degenerate cases: a child ended by a signal has code -1; a directory that
// cannot be made throws std::runtime_error (the test then fails, naming it).
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hardening/process.hpp"

namespace alhazen_test {

/// How one run of the tool ended.
struct CliRun {
    int code = -1;         ///< the exit status, or -1 when the shell did not exit normally
    std::string out, err;  ///< standard output and standard error, byte for byte
};

/// Runs `alhazen ARGS` (ARGS as shell words) in a fresh temporary directory
/// with `input` on standard input; `tag` names the directory (/tmp/alhazen_TAG_XXXXXX).
inline CliRun run_cli_shell(const std::string& args, const std::string& input = "", const char* tag = "cli") {
    TempDir dir(tag);
    if (dir.path.empty()) throw std::runtime_error(std::string("mkdtemp failed for /tmp/alhazen_") + tag);
    { std::ofstream(dir.file("in"), std::ios::binary) << input; }
    const std::string cmd = "cd '" + dir.path + "' && '" + ALHAZEN_CLI_PATH + "' " + args + " <in >out 2>err";
    const int status = std::system(cmd.c_str());
    CliRun r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp_file(dir.file("out"));
    r.err = slurp_file(dir.file("err"));
    return r;
}

/// The lines of `text`, without their '\n' (a final line without one counts).
inline std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

/// True when `part` occurs in `s`.
inline bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace alhazen_test
