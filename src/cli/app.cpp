// The option framework of the command-line tool on top of CLI11
// (src/cli/app.hpp has the rules).  CLI11 tokenises and matches names; every
// valued option is bound to a raw string with the TakeLast policy so that its
// occurrence count tells a repeated option apart, and converted here after
// the parse, which keeps the messages and the reading of numbers ours.
// Degenerate cases: CLI11's own exceptions (missing value, value to a flag)
// are translated to the one message style; anything CLI11 reports that we do
// not recognise is passed on with its own text, still as a usage error.
#include "cli/app.hpp"

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>

#include "alhazen/alhazen.hpp"
#include "formats/output_file.hpp"
#include "formats/json_writer.hpp"

namespace alhazen::cli {

struct App::Entry {
    std::string names;       // CLI11 names, e.g. "-o,--output"
    std::string display;     // "--output"
    std::string value_name;  // "FILE"; empty for a flag
    std::string help;
    std::string raw;         // the value as given (valued options)
    bool positional = false;
    CLI::Option* option = nullptr;
    std::function<std::string(const std::string&)> convert;
};

App::App(std::string command, std::string text)
    : command_(std::move(command)), text_(std::move(text)),
      version_note_("output format version " + std::to_string(formats::output_format_version)),
      cli_(std::make_unique<CLI::App>("", "alhazen " + command_)) {
    cli_->set_help_flag();  // -h/--help and --version are ours (parse())
    cli_->allow_extras();   // unknown options and arguments: reported by us
}

App::~App() = default;

std::string App::display_name(const std::string& names) {
    std::string best, item;
    auto consider = [&](const std::string& n) {
        if (n.empty()) return;
        if (best.empty() || (n.rfind("--", 0) == 0 && best.rfind("--", 0) != 0)) best = n;
    };
    for (char c : names) {
        if (c == ',') {
            consider(item);
            item.clear();
        } else if (c != ' ') {
            item.push_back(c);
        }
    }
    consider(item);
    return best;
}

std::string App::one_of(const std::vector<std::string>& words) {
    std::string s;
    for (std::size_t i = 0; i < words.size(); ++i) {
        if (i) s += i + 1 == words.size() ? " or " : ", ";
        s += words[i];
    }
    return s;
}

std::string App::parse_unsigned(const std::string& name, const std::string& text, std::uint64_t lo, std::uint64_t hi,
                                Radix radix, std::uint64_t& out) {
    const std::string reason = name + " must be an integer from " + std::to_string(lo) + " to " + std::to_string(hi) +
                               (radix == Radix::hex_too ? " (decimal or 0x hex)" : "") + ", got '" + text + "'";
    constexpr std::uint64_t top = std::numeric_limits<std::uint64_t>::max();
    std::uint64_t v = 0;
    auto digit = [](char c) { return c >= '0' && c <= '9'; };
    if (radix == Radix::hex_too && text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X')) {
        for (std::size_t i = 2; i < text.size(); ++i) {
            const char c = text[i];
            int d = digit(c) ? c - '0' : (c >= 'a' && c <= 'f') ? c - 'a' + 10 : (c >= 'A' && c <= 'F') ? c - 'A' + 10 : -1;
            if (d < 0 || v > (top >> 4)) return reason;
            v = v << 4 | static_cast<std::uint64_t>(d);
        }
    } else {
        // digits [. digits] [(e|E) [+] digits], an exact integer.
        std::size_t i = 0;
        std::string mantissa;
        long long exp10 = 0;
        while (i < text.size() && digit(text[i])) mantissa.push_back(text[i++]);
        if (i < text.size() && text[i] == '.') {
            ++i;
            while (i < text.size() && digit(text[i])) mantissa.push_back(text[i++]), --exp10;
        }
        if (mantissa.empty()) return reason;
        if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
            ++i;
            if (i < text.size() && text[i] == '+') ++i;
            if (i >= text.size()) return reason;
            long long e = 0;
            while (i < text.size() && digit(text[i])) {
                e = e * 10 + (text[i++] - '0');
                if (e > 100000) return reason;
            }
            exp10 += e;
        }
        if (i != text.size()) return reason;
        mantissa.erase(0, mantissa.find_first_not_of('0'));
        while (exp10 < 0 && !mantissa.empty() && mantissa.back() == '0') mantissa.pop_back(), ++exp10;
        if (!mantissa.empty()) {
            if (exp10 < 0) return reason;  // not an integer (1.5, 1e-3)
            for (char c : mantissa) {
                const auto d = static_cast<std::uint64_t>(c - '0');
                if (v > (top - d) / 10) return reason;
                v = v * 10 + d;
            }
            for (long long k = 0; k < exp10; ++k) {
                if (v > top / 10) return reason;
                v *= 10;
            }
        }
    }
    if (v < lo || v > hi) return reason;
    out = v;
    return std::string();
}

void App::flag(const std::string& names, bool& target, const std::string& help) {
    auto e = std::make_unique<Entry>();
    e->names = names;
    e->display = display_name(names);
    e->help = help;
    e->option = cli_->add_flag(names, target)->disable_flag_override();
    entries_.push_back(std::move(e));
}

void App::custom(const std::string& names, const std::string& value_name, const std::string& help,
                 std::function<std::string(const std::string&)> convert) {
    auto e = std::make_unique<Entry>();
    e->names = names;
    e->display = display_name(names);
    e->value_name = value_name;
    e->help = help;
    e->convert = std::move(convert);
    e->option = cli_->add_option(names, e->raw)->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    entries_.push_back(std::move(e));
}

void App::text(const std::string& names, const std::string& value_name, std::string& target, const std::string& help) {
    const std::string name = display_name(names);
    custom(names, value_name, help, [&target, name](const std::string& v) {
        if (v.empty()) return "option " + name + " needs a value";
        target = v;
        return std::string();
    });
}

void App::positional(const std::string& name, std::string& target, const std::string& help) {
    auto e = std::make_unique<Entry>();
    e->names = name;
    e->display = name;
    e->help = help;
    e->positional = true;
    e->option = cli_->add_option(name, target)->expected(1);
    entries_.push_back(std::move(e));
}

void App::check(std::function<std::string()> fn) { checks_.push_back(std::move(fn)); }

void App::add_threads(unsigned& target) {
    number("--threads", "N", target, 0, std::numeric_limits<unsigned>::max(),
           "worker threads, 0 = all cores (default 0); more than 256 is\n"
           "capped at 256, and at the amount of work; the output does not\n"
           "depend on N");
}

void App::add_output(std::string& target, const std::string& what) {
    text("-o,--output", "FILE", target,
         "write " + what + " to FILE ('-' = standard output, the default);\n"
         "a regular file is replaced atomically (temporary, then rename),\n"
         "a device or FIFO is written through");
}

void App::set_version_note(std::string note) { version_note_ = std::move(note); }

void App::set_epilog(std::string text) { epilog_ = std::move(text); }

std::string App::help() const {
    std::string h = text_;
    if (!h.empty() && h.back() != '\n') h += '\n';
    if (!h.empty() && h.compare(h.size() - std::min<std::size_t>(h.size(), 2), 2, "\n\n") != 0) h += '\n';
    constexpr std::size_t column = 21;
    auto item = [&](const std::string& left, const std::string& text) {
        std::string line = "  " + left;
        line += line.size() < column ? std::string(column - line.size(), ' ') : std::string(" ");
        std::size_t start = 0;
        for (;;) {
            std::size_t nl = text.find('\n', start);
            line += text.substr(start, nl == std::string::npos ? std::string::npos : nl - start);
            line += '\n';
            if (nl == std::string::npos) break;
            line += std::string(column, ' ');
            start = nl + 1;
        }
        h += line;
    };
    bool any_positional = false;
    for (const auto& e : entries_)
        if (e->positional && !e->help.empty()) any_positional = true;
    if (any_positional) {
        h += "Arguments:\n";
        for (const auto& e : entries_)
            if (e->positional && !e->help.empty()) item(e->display, e->help);
        h += '\n';
    }
    h += "Options:\n";
    for (const auto& e : entries_) {
        if (e->positional) continue;
        std::string left;
        std::size_t start = 0;
        for (;;) {
            std::size_t comma = e->names.find(',', start);
            if (!left.empty()) left += ", ";
            left += e->names.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
            if (comma == std::string::npos) break;
            start = comma + 1;
        }
        if (!e->value_name.empty()) left += " " + e->value_name;
        item(left, e->help);
    }
    item("-h, --help", "this text");
    item("--version", "the version");
    if (!epilog_.empty()) {
        h += '\n';
        h += epilog_;
        if (epilog_.back() != '\n') h += '\n';
    }
    return h;
}

int App::usage_error(const std::string& reason) const {
    // A reason that carries its own "(see '...')" (the family parser's) keeps
    // it as "; see '...'", so the line ends with exactly one "(see ...)".
    std::string r = reason;
    for (char& c : r)
        if (c == '\n' || c == '\r') c = ' ';  // one line, whatever the reason holds
    if (auto p = r.rfind(" (see '"); p != std::string::npos && r.size() >= 2 && r.compare(r.size() - 2, 2, "')") == 0)
        r = r.substr(0, p) + "; see " + r.substr(p + 6, r.size() - p - 7);
    std::fprintf(stderr, "alhazen %s: %s (see 'alhazen %s --help')\n", command_.c_str(), r.c_str(), command_.c_str());
    return exit_usage;
}

int App::fail(const std::string& reason, int code) const {
    std::fprintf(stderr, "alhazen %s: %s\n", command_.c_str(), reason.c_str());
    return code;
}

bool write_stdout(const std::string& text) {
    const bool ok = text.empty() || std::fwrite(text.data(), 1, text.size(), stdout) == text.size();
    return std::fflush(stdout) == 0 && ok && !std::ferror(stdout);
}

Output::Output(const App& app) : app_(app), file_(std::make_unique<formats::OutputFile>()) {}

Output::~Output() = default;

bool Output::open(const std::string& path) {
    errno_ = 0;
    return app_.open_output(*file_, path);
}

bool Output::write(const std::string& text) {
    if (errno_ || !file_->write(text)) return false;
    if (file_->kind() == formats::OutputFile::Kind::atomic_replace) return true;
    std::FILE* f = file_->stream();
    errno = 0;
    if (f && std::fflush(f) == 0 && !std::ferror(f)) return true;
    errno_ = errno ? errno : EIO;
    return false;
}

bool Output::finish() {
    if (errno_) {
        const std::string name =
            file_->kind() == formats::OutputFile::Kind::standard_output ? "standard output" : "'" + file_->path() + "'";
        file_->abort();
        app_.fail("write error on " + name + ": " + std::strerror(errno_));
        return false;
    }
    return app_.finish_output(*file_);
}

void Output::abort() noexcept { file_->abort(); }

bool App::open_output(formats::OutputFile& out, const std::string& path) const {
    std::string error;
    if (out.open(path, error)) return true;
    fail(error);
    return false;
}

bool App::finish_output(formats::OutputFile& out) const {
    std::string error;
    if (out.commit(error)) return true;
    fail(error);
    return false;
}

bool App::given(const std::string& name) const {
    for (const auto& e : entries_) {
        if (e->display == name || ("," + e->names + ",").find("," + name + ",") != std::string::npos)
            return e->option->count() > 0;
    }
    return false;
}

int App::parse(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--") break;
        if (a == "-h" || a == "--help" || a == "--version") {
            const std::string text = a == "--version" ? "alhazen " + std::string(version()) + " (" + version_note_ + ")\n"
                                                      : help();
            if (write_stdout(text)) return exit_ok;
            return fail(std::string("write error on standard output: ") + std::strerror(errno));
        }
    }
    try {
        cli_->parse(argc, argv);
    } catch (const std::exception& err) {  // CLI::ParseError, or anything else CLI11 throws
        std::string what = err.what();
        // Translate CLI11's messages for the cases it detects itself.
        const std::string override_tail = " was given a disallowed flag override";
        if (auto p = what.find(override_tail); p != std::string::npos) {
            std::string name = what.substr(0, p);
            if (name.rfind("-", 0) != 0) name = (name.size() == 1 ? "-" : "--") + name;
            return usage_error("option " + name + " takes no value");
        }
        if (auto colon = what.find(": "); colon != std::string::npos && what.find(" required ") != std::string::npos &&
                                          what.size() > 8 && what.compare(what.size() - 8, 8, " missing") == 0)
            return usage_error("option " + what.substr(0, colon) + " needs a value");
        return usage_error(what);
    }
    for (const std::string& extra : cli_->remaining()) {
        if (extra == "--") continue;
        if (extra.size() > 1 && extra[0] == '-') {
            const std::string name = extra.substr(0, extra.find('='));
            return usage_error("unknown option '" + name + "'");
        }
        return usage_error("unexpected argument '" + extra + "'");
    }
    for (const auto& e : entries_)
        if (!e->positional && !e->value_name.empty() && e->option->count() > 1)
            return usage_error("option " + e->display + " given more than once (it takes one value)");
    for (const auto& e : entries_)
        if (e->convert && e->option->count() > 0) {
            const std::string reason = e->convert(e->raw);
            if (!reason.empty()) return usage_error(reason);
        }
    for (const auto& fn : checks_) {
        const std::string reason = fn();
        if (!reason.empty()) return usage_error(reason);
    }
    return -1;
}

}  // namespace alhazen::cli
