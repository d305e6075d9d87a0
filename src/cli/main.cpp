// alhazen command-line tool: dispatches to the registered subcommands
// (docs/cli.md, "Commands").
//   alhazen COMMAND [OPTIONS]    runs COMMAND (its options: src/cli/app.hpp)
//   alhazen help [COMMAND]       the top-level help, or COMMAND's help
//   alhazen --help | -h          the top-level help
//   alhazen --version            the version
// Degenerate cases: no command prints the usage on stderr (exit 2); an
// unknown command or top-level option is a usage error in the one style
// "alhazen: <reason> (see 'alhazen --help')" (exit 2); a write error while
// printing help is exit 1; an exception escaping a command is reported
// with exit 1 (never std::terminate).  SIGPIPE is ignored, so a closed
// reader is a write error reported with exit 1, not a silent death.
#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>

#include "alhazen/alhazen.hpp"
#include "cli/app.hpp"
#include "cli/command.hpp"

namespace alhazen::cli {

std::vector<Command>& commands() {
    static std::vector<Command> all;
    return all;
}

Registration::Registration(Command c) {
    auto& all = commands();
    all.push_back(c);
    std::sort(all.begin(), all.end(), [](const Command& a, const Command& b) { return std::strcmp(a.name, b.name) < 0; });
}

}  // namespace alhazen::cli

namespace {

std::string usage_text() {
    std::string s = std::string("alhazen ") + alhazen::version() +
                    ": certified point of reflection on a sphere\n\n"
                    "Usage: alhazen COMMAND [OPTIONS]\n"
                    "       alhazen COMMAND --help   (or: alhazen help COMMAND)\n\nCommands:\n";
    char buf[256];
    for (const auto& c : alhazen::cli::commands()) {
        std::snprintf(buf, sizeof buf, "  %-10s %s\n", c.name, c.summary);
        s += buf;
    }
    s += "\nOptions:\n  -h, --help  this text\n  --version   the version\n"
         "\nEvery command takes -h/--help and --version; the options common to the commands\n"
         "(--threads, --output, --format, --numbers) mean the same everywhere.\n"
         "Documentation: docs/cli.md\n";
    return s;
}

int print(const std::string& text) {
    if (alhazen::cli::write_stdout(text)) return 0;
    std::fprintf(stderr, "alhazen: write error on standard output: %s\n", std::strerror(errno));
    return 1;
}

int usage(const std::string& reason) {
    std::fprintf(stderr, "alhazen: %s (see 'alhazen --help')\n", reason.c_str());
    return 2;
}

const alhazen::cli::Command* find(const std::string& name) {
    for (const auto& c : alhazen::cli::commands())
        if (name == c.name) return &c;
    return nullptr;
}

// Runs a command; an exception that escapes it (a bug, or memory exhausted
// outside a record) is reported with exit 1 instead of std::terminate.
int run(const alhazen::cli::Command& c, int argc, char** argv) {
    try {
        return c.run(argc, argv);
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "alhazen %s: memory exhausted\n", c.name);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "alhazen %s: internal error: %s\n", c.name, e.what());
    }
    return 1;
}

}  // namespace

int main(int argc, char** argv) {
    // A closed reader is a write error (EPIPE) reported with exit 1.  An
    // ignored SIGPIPE is inherited across exec: verify's --run resets it to
    // the default in the user's program (src/datasets/verify_run.cpp).
    std::signal(SIGPIPE, SIG_IGN);
    if (argc < 2) {
        std::fputs(usage_text().c_str(), stderr);
        return 2;
    }
    const std::string word = argv[1];
    if (word == "--help" || word == "-h") return print(usage_text());
    if (word == "--version") return print(std::string("alhazen ") + alhazen::version() + "\n");
    if (word == "help") {
        if (argc == 2) return print(usage_text());
        if (argc > 3) return usage("help takes one command name");
        const auto* c = find(argv[2]);
        if (!c) return usage("unknown command '" + std::string(argv[2]) + "'");
        char name[64], help[] = "--help";
        std::snprintf(name, sizeof name, "%s", c->name);
        char* args[] = {name, help, nullptr};
        return run(*c, 2, args);
    }
    if (word.size() > 1 && word[0] == '-') return usage("unknown option '" + word + "'");
    const auto* c = find(word);
    if (!c) return usage("unknown command '" + word + "'");
    return run(*c, argc - 1, argv + 1);
}
