// Outputs never replace what they should write through (issue 14, items 1
// and 2; docs/hardening.md, "Outputs" and "Concurrent writers").
//
// Everything happens inside a fresh mkdtemp directory: the character device
// nodes are made there with mknod (1,3 = a null device, 1,7 = a full
// device), the FIFO with mkfifo, the symlinks point inside it.  No output
// ever names a real /dev path or anything outside the directory.  Device
// nodes need root (CI runs as root); without it those cases are reported
// and skipped, the others still run.
//
// Checked, for the formats::OutputFile API and for `alhazen generate
// --output X` / `--manifest X`:
//   - a device node stays a character device and gets the bytes (null);
//   - the full device gives a reported error (commit false / exit 1) that
//     names the path and strerror(ENOSPC);
//   - a FIFO stays a FIFO and its reader gets exactly the bytes;
//   - a symlink stays a symlink (same link text) and what it points to gets
//     the content (a regular file replaced atomically, a device written
//     through, a pipe behind a /proc/self/fd link, like /dev/stdout, written
//     through: the link points to this test's own pipe);
//   - a device, FIFO or pipe --output gets no default manifest beside it
//     (FILE.manifest.json only beside a regular file);
//   - a directory target, a missing directory and a dangling link are
//     errors naming the path, and nothing is created;
//   - a regular file is replaced atomically: the new content, the old mode,
//     no temporary left; abort and the destructor leave the old file and no
//     temporary;
//   - every command whose standard output is a full device (a write
//     error: ENOSPC) exits 1 and reports a write error on standard output (issue 14, item 5:
//     verify, plot and bench used to exit 0 with the report lost), and so
//     does every --output to the full device;
//   - two concurrent generate runs (different seeds) to the same --output
//     leave exactly one run's complete output and the manifest of that same
//     run (`alhazen verify --check-manifest` passes).
#define BOOST_TEST_MODULE hardening_outputs
#include <boost/test/unit_test.hpp>

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "formats/output_file.hpp"
#include "hardening/process.hpp"

using namespace alhazen_test;
using alhazen::formats::OutputFile;

namespace {

mode_t file_type(const std::string& p) {
    struct stat st;
    return ::lstat(p.c_str(), &st) == 0 ? (st.st_mode & S_IFMT) : 0;
}

mode_t file_mode(const std::string& p) {
    struct stat st;
    return ::lstat(p.c_str(), &st) == 0 ? (st.st_mode & 07777) : 0;
}

std::string link_text(const std::string& p) {
    char buf[4096];
    ssize_t n = ::readlink(p.c_str(), buf, sizeof buf);
    return n < 0 ? std::string() : std::string(buf, static_cast<std::size_t>(n));
}

// Names in the directory other than those listed (temporaries left behind).
std::vector<std::string> extra_entries(const std::string& dir, const std::vector<std::string>& known) {
    std::vector<std::string> extra;
    if (DIR* d = ::opendir(dir.c_str())) {
        while (dirent* e = ::readdir(d)) {
            std::string n = e->d_name;
            if (n == "." || n == "..") continue;
            bool k = false;
            for (const auto& x : known) k = k || x == n;
            if (!k) extra.push_back(n);
        }
        ::closedir(d);
    }
    return extra;
}

bool is_root_able_to_mknod(const TempDir& dir) {
    std::string probe = dir.file("probe_node");
    if (::mknod(probe.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) return false;
    ::unlink(probe.c_str());
    return true;
}

// Makes dir/name a character device (1, minor); false when not permitted.
bool make_char_device(const TempDir& dir, const std::string& name, unsigned minor) {
    return ::mknod(dir.file(name).c_str(), S_IFCHR | 0666, makedev(1, minor)) == 0;
}

// A reader of a FIFO on its own thread: opens it (blocking until a writer
// comes), reads to EOF.
struct FifoReader {
    std::string got;
    std::thread th;
    std::string path;
    explicit FifoReader(const std::string& p) : path(p) {
        th = std::thread([this] {
            int fd = ::open(path.c_str(), O_RDONLY);
            if (fd < 0) return;
            char buf[65536];
            ssize_t n;
            while ((n = ::read(fd, buf, sizeof buf)) > 0) got.append(buf, static_cast<std::size_t>(n));
            ::close(fd);
        });
    }
    // Joins the reader; a reader still waiting in open() (no writer ever
    // came, e.g. the writer failed first) is released by opening the FIFO
    // for writing once (non-blocking: fails harmlessly when nobody reads).
    void join() {
        if (!th.joinable()) return;
        int fd = ::open(path.c_str(), O_WRONLY | O_NONBLOCK);
        if (fd >= 0) ::close(fd);
        th.join();
    }
    ~FifoReader() { join(); }
};

bool api_write(const std::string& path, const std::string& text, std::string& err) {
    OutputFile f;
    if (!f.open(path, err)) return false;
    BOOST_TEST(f.write(text));
    return f.commit(err);
}

std::vector<std::string> gen(const std::string& seed, const std::string& count, std::vector<std::string> extra) {
    std::vector<std::string> a = {ALHAZEN_CLI_PATH, "generate", "--seed", seed, "--count", count,
                                  "--families", "generic", "--threads", "1", "--no-progress"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
}

// Runs a generate whose output goes to a FIFO; the FIFO is read on a
// thread.  Returns the process result and what the reader got.
ProcessResult run_with_fifo_reader(const std::vector<std::string>& argv, const std::string& fifo, const TempDir& dir,
                                   std::string& got) {
    FifoReader reader(fifo);
    ProcessResult r = run_process(argv, "", dir, 120);
    reader.join();
    got = reader.got;
    return r;
}

}  // namespace

// ---------------------------------------------------------------- the API

BOOST_AUTO_TEST_CASE(api_regular_file_new_and_replaced) {
    TempDir dir("outputs");
    const std::string p = dir.file("out.txt");
    std::string err;
    BOOST_TEST(api_write(p, "first\n", err), err);
    BOOST_TEST(slurp_file(p) == "first\n");
    BOOST_TEST(file_type(p) == S_IFREG);
    ::chmod(p.c_str(), 0640);
    BOOST_TEST(api_write(p, "second, longer content\n", err), err);
    BOOST_TEST(slurp_file(p) == "second, longer content\n");
    BOOST_TEST(file_mode(p) == 0640u, "a replaced file keeps its mode");
    BOOST_TEST(extra_entries(dir.path, {"out.txt"}).empty(), "temporary left behind");
}

BOOST_AUTO_TEST_CASE(api_temporary_is_unique_hidden_and_beside_the_target) {
    TempDir dir("outputs");
    const std::string p = dir.file("data.jsonl");
    OutputFile a, b;
    std::string err;
    BOOST_REQUIRE(a.open(p, err));
    BOOST_REQUIRE(b.open(p, err));
    BOOST_TEST((a.kind() == OutputFile::Kind::atomic_replace));
    BOOST_TEST(a.temporary() != b.temporary());
    for (const auto* f : {&a, &b}) {
        const std::string& t = f->temporary();
        BOOST_TEST(t.rfind(dir.path + "/.data.jsonl.", 0) == 0, t);
        BOOST_TEST(t.size() > 4);
        BOOST_TEST(t.compare(t.size() - 4, 4, ".tmp") == 0, t);
        BOOST_TEST(file_type(t) == S_IFREG);
    }
    BOOST_TEST(!file_exists(p), "nothing is published before commit");
    a.write("from a\n");
    b.write("from b\n");
    BOOST_TEST(a.commit(err), err);
    BOOST_TEST(slurp_file(p) == "from a\n");
    BOOST_TEST(b.commit(err), err);
    BOOST_TEST(slurp_file(p) == "from b\n", "the last complete commit wins");
    BOOST_TEST(extra_entries(dir.path, {"data.jsonl"}).empty());
}

BOOST_AUTO_TEST_CASE(api_abort_and_destructor_leave_the_old_file) {
    TempDir dir("outputs");
    const std::string p = dir.file("keep.txt");
    write_file(p, "old\n");
    std::string err;
    {
        OutputFile f;
        BOOST_REQUIRE(f.open(p, err));
        f.write("partial");
        f.abort();
        f.abort();  // idempotent
    }
    {
        OutputFile f;
        BOOST_REQUIRE(f.open(p, err));
        f.write("partial");
    }  // destructor
    {
        OutputFile f;
        BOOST_REQUIRE(f.open(p, err));
        OutputFile g(std::move(f));  // the moved-to object owns the temporary
        g.write("moved");
    }
    BOOST_TEST(slurp_file(p) == "old\n");
    BOOST_TEST(extra_entries(dir.path, {"keep.txt"}).empty(), "temporary left behind");
}

// A large atomic file is synced in the background while it is written
// (output_file.cpp, "Background durability"): past 8 MiB a helper thread
// fdatasyncs, commit() still fsyncs and renames, and the published bytes are
// exactly the bytes written (pieces of 1 MiB, the pipeline's direct writes,
// and small ones through the stream's buffer, interleaved).  A small file
// never starts the helper.  Moving the open file and aborting it with the
// helper running leaves the old file and no temporary.
BOOST_AUTO_TEST_CASE(api_large_file_synced_in_the_background) {
    TempDir dir("outputs");
    const std::string p = dir.file("big.bin");
    std::string err, expected;
    {
        OutputFile f;
        BOOST_REQUIRE(f.open(p, err));
        std::string piece(std::size_t{1} << 20, '\0');
        for (int k = 0; k < 10; ++k) {
            for (std::size_t i = 0; i < piece.size(); ++i) piece[i] = static_cast<char>('a' + (i * 7 + static_cast<std::size_t>(k)) % 26);
            const std::string small = "piece " + std::to_string(k) + "\n";
            BOOST_REQUIRE(f.write(piece));
            BOOST_REQUIRE(f.write(small));
            expected += piece;
            expected += small;
        }
        // The helper runs on its own schedule: wait (bounded) until it synced once.
        for (int i = 0; i < 2000 && f.background_syncs() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
        BOOST_TEST(f.background_syncs() >= 1u, "no background fdatasync after 10 MiB");
        BOOST_TEST(f.commit(err), err);
        BOOST_TEST(f.background_syncs() >= 1u);
    }
    BOOST_TEST((slurp_file(p) == expected), "the published file differs from the bytes written");
    BOOST_TEST(extra_entries(dir.path, {"big.bin"}).empty(), "temporary left behind");
    {
        OutputFile f;
        BOOST_REQUIRE(f.open(p, err));
        BOOST_TEST(f.write(std::string(std::size_t{1} << 20, 'x')));
        BOOST_TEST(f.commit(err), err);
        BOOST_TEST(f.background_syncs() == 0u, "a 1 MiB file started the helper");
    }
    BOOST_TEST(slurp_file(p) == std::string(std::size_t{1} << 20, 'x'));
    {
        OutputFile f;
        BOOST_REQUIRE(f.open(p, err));
        const std::string piece(std::size_t{1} << 20, 'y');
        for (int k = 0; k < 9; ++k) BOOST_REQUIRE(f.write(piece));
        OutputFile g(std::move(f));  // the helper belongs to the moved-to object
        BOOST_REQUIRE(g.write(piece));
        g.abort();
    }
    BOOST_TEST(slurp_file(p) == std::string(std::size_t{1} << 20, 'x'), "abort changed the old file");
    BOOST_TEST(extra_entries(dir.path, {"big.bin"}).empty(), "temporary left behind");
}

BOOST_AUTO_TEST_CASE(api_directory_missing_directory_and_dangling_link_are_errors) {
    TempDir dir("outputs");
    ::mkdir(dir.file("d").c_str(), 0755);
    ::symlink("nowhere", dir.file("dangling").c_str());
    ::symlink("d", dir.file("link_to_dir").c_str());
    for (const std::string name : {"d", "link_to_dir", "missing/out.txt", "dangling"}) {
        BOOST_TEST_CONTEXT(name) {
            const std::string p = dir.file(name);
            OutputFile f;
            std::string err;
            BOOST_TEST(!f.open(p, err));
            BOOST_TEST(err.find(p) != std::string::npos, "error does not name the path: " << err);
        }
    }
    std::string err;
    OutputFile f;
    BOOST_TEST(!f.open(dir.file("d"), err));
    BOOST_TEST(err.find("directory") != std::string::npos, err);
    BOOST_TEST(file_type(dir.file("d")) == S_IFDIR);
    BOOST_TEST(link_text(dir.file("dangling")) == "nowhere");
    BOOST_TEST(!file_exists(dir.file("nowhere")), "a dangling link's target must not be created");
    BOOST_TEST(extra_entries(dir.path, {"d", "dangling", "link_to_dir"}).empty());
    BOOST_TEST(extra_entries(dir.file("d"), {}).empty());
}

BOOST_AUTO_TEST_CASE(api_symlink_to_regular_file_stays_a_link) {
    TempDir dir("outputs");
    write_file(dir.file("real.txt"), "old\n");
    BOOST_REQUIRE(::symlink("real.txt", dir.file("link").c_str()) == 0);
    std::string err;
    BOOST_TEST(api_write(dir.file("link"), "through the link\n", err), err);
    BOOST_TEST(file_type(dir.file("link")) == S_IFLNK);
    BOOST_TEST(link_text(dir.file("link")) == "real.txt");
    BOOST_TEST(slurp_file(dir.file("real.txt")) == "through the link\n");
    BOOST_TEST(extra_entries(dir.path, {"real.txt", "link"}).empty());
}

BOOST_AUTO_TEST_CASE(api_symlink_to_a_pipe_like_dev_stdout) {
    // /dev/stdout is a link to /proc/self/fd/1, a "magic" link to a pipe that
    // has no path of its own (realpath fails).  Here: a link in the temp dir
    // to /proc/self/fd/W, W the write end of this test's own pipe.
    TempDir dir("outputs");
    int fds[2];
    BOOST_REQUIRE(::pipe(fds) == 0);
    const std::string link = dir.file("stdout");
    BOOST_REQUIRE(::symlink(("/proc/self/fd/" + std::to_string(fds[1])).c_str(), link.c_str()) == 0);
    std::string err;
    {
        OutputFile f;
        BOOST_REQUIRE_MESSAGE(f.open(link, err), err);
        BOOST_TEST((f.kind() == OutputFile::Kind::write_through));
        BOOST_TEST(f.write("through the pipe\n"));
        BOOST_TEST(f.commit(err), err);
    }
    ::close(fds[1]);
    std::string got;
    char buf[256];
    ssize_t n;
    while ((n = ::read(fds[0], buf, sizeof buf)) > 0) got.append(buf, static_cast<std::size_t>(n));
    ::close(fds[0]);
    BOOST_TEST(got == "through the pipe\n");
    BOOST_TEST(file_type(link) == S_IFLNK);
    BOOST_TEST(extra_entries(dir.path, {"stdout"}).empty());
}

BOOST_AUTO_TEST_CASE(api_own_descriptor_names_continue_the_open_file) {
    // /dev/fd/N, /proc/self/fd/N (and /dev/stdout, a link to fd 1) name our
    // own descriptor: when it is a regular file opened for appending, the
    // bytes must be appended through it, never written to a temporary renamed
    // over the file (which would drop what was there and what comes after).
    TempDir dir("outputs");
    const std::string log = dir.file("log");
    write_file(log, "OLD\n");
    const int fd = ::open(log.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    BOOST_REQUIRE(fd >= 0);
    const std::string link = dir.file("to_fd");
    BOOST_REQUIRE(::symlink(("/proc/self/fd/" + std::to_string(fd)).c_str(), link.c_str()) == 0);
    std::string err;
    for (const std::string& name : {"/dev/fd/" + std::to_string(fd), "/proc/self/fd/" + std::to_string(fd), link}) {
        OutputFile f;
        BOOST_REQUIRE_MESSAGE(f.open(name, err), err);
        BOOST_TEST((f.kind() == OutputFile::Kind::write_through), name);
        BOOST_TEST(f.write("via " + name + "\n"));
        BOOST_TEST(f.commit(err), err);
    }
    BOOST_REQUIRE(::write(fd, "TRAILER\n", 8) == 8);
    ::close(fd);
    const std::string fdname = std::to_string(fd);
    BOOST_TEST(slurp_file(log) == "OLD\nvia /dev/fd/" + fdname + "\nvia /proc/self/fd/" + fdname + "\nvia " + link +
                                      "\nTRAILER\n");
    BOOST_TEST(file_type(link) == S_IFLNK);
    BOOST_TEST(extra_entries(dir.path, {"log", "to_fd"}).empty());
}

BOOST_AUTO_TEST_CASE(cli_output_dev_stdout_appends_to_the_redirected_file) {
    // `alhazen solve --example -o /dev/stdout >> log`: the shell opened log for
    // appending; the answers must follow its old content, not replace it.
    TempDir dir("outputs");
    const std::string log = dir.file("log");
    write_file(log, "OLD\n");
    const std::string cmd = "'" + std::string(ALHAZEN_CLI_PATH) + "' classify --example --output /dev/stdout >> '" + log +
                            "' && echo TRAILER >> '" + log + "'";
    ProcessResult r = run_process({"/bin/sh", "-c", cmd}, "", dir, 120);
    BOOST_TEST(r.exited);
    BOOST_TEST(r.code == 0, r.err);
    const std::string got = slurp_file(log);
    BOOST_TEST(got.rfind("OLD\n{\"line\":3,\"status\":\"reflects\"", 0) == 0, got);
    BOOST_TEST(got.size() > 12);
    BOOST_TEST(got.compare(got.size() - 8, 8, "TRAILER\n") == 0, got);
    BOOST_TEST(file_type(log) == S_IFREG);
}

BOOST_AUTO_TEST_CASE(api_fifo_stays_a_fifo_and_the_reader_gets_the_bytes) {
    TempDir dir("outputs");
    const std::string p = dir.file("fifo");
    BOOST_REQUIRE(::mkfifo(p.c_str(), 0600) == 0);
    std::string text;
    for (int i = 0; i < 20000; ++i) text += "line " + std::to_string(i) + "\n";  // > a pipe buffer
    FifoReader reader(p);
    std::string err;
    OutputFile f;
    BOOST_REQUIRE(f.open(p, err));
    BOOST_TEST((f.kind() == OutputFile::Kind::write_through));
    BOOST_TEST(f.write(text));
    BOOST_TEST(f.commit(err), err);
    reader.join();
    BOOST_TEST(reader.got == text);
    BOOST_TEST(file_type(p) == S_IFIFO);
    BOOST_TEST(extra_entries(dir.path, {"fifo"}).empty());
}

BOOST_AUTO_TEST_CASE(api_device_nodes) {
    TempDir dir("outputs");
    if (!is_root_able_to_mknod(dir)) {
        BOOST_TEST_MESSAGE("mknod not permitted (not root): device-node cases skipped");
        return;
    }
    BOOST_REQUIRE(make_char_device(dir, "null", 3));
    BOOST_REQUIRE(make_char_device(dir, "full", 7));
    BOOST_REQUIRE(::symlink("null", dir.file("link_to_null").c_str()) == 0);
    std::string err;
    {
        OutputFile f;
        BOOST_REQUIRE(f.open(dir.file("null"), err));
        BOOST_TEST((f.kind() == OutputFile::Kind::write_through));
        BOOST_TEST(f.write(std::string(3 << 20, 'x')));
        BOOST_TEST(f.commit(err), err);
    }
    BOOST_TEST(api_write(dir.file("link_to_null"), "via link\n", err), err);
    {
        OutputFile f;
        BOOST_REQUIRE(f.open(dir.file("full"), err));
        f.write("does not fit\n");
        BOOST_TEST(!f.commit(err));
        BOOST_TEST(err.find(dir.file("full")) != std::string::npos, err);
        BOOST_TEST(err.find(std::strerror(ENOSPC)) != std::string::npos, err);
    }
    BOOST_TEST(file_type(dir.file("null")) == S_IFCHR);
    BOOST_TEST(file_type(dir.file("full")) == S_IFCHR);
    BOOST_TEST(file_type(dir.file("link_to_null")) == S_IFLNK);
    BOOST_TEST(link_text(dir.file("link_to_null")) == "null");
    BOOST_TEST(extra_entries(dir.path, {"null", "full", "link_to_null"}).empty());
}

BOOST_AUTO_TEST_CASE(api_standard_output) {
    OutputFile f;
    std::string err;
    BOOST_REQUIRE(f.open("-", err));
    BOOST_TEST((f.kind() == OutputFile::Kind::standard_output));
    BOOST_TEST(f.stream() == stdout);
    BOOST_TEST(f.commit(err), err);
    // commit() must neither close nor replace descriptor 1: it is still open,
    // and it is still the same open file as before.
    BOOST_TEST(::fcntl(STDOUT_FILENO, F_GETFD) != -1, "standard output must stay open after commit");
    BOOST_TEST(std::fflush(stdout) == 0);
}

// ---------------------------------------------------------------- the CLI

BOOST_AUTO_TEST_CASE(cli_generate_to_special_files) {
    TempDir dir("outputs");
    const bool nodes = is_root_able_to_mknod(dir);
    if (!nodes) BOOST_TEST_MESSAGE("mknod not permitted (not root): device-node cases skipped");
    if (nodes) {
        BOOST_REQUIRE(make_char_device(dir, "null", 3));
        BOOST_REQUIRE(make_char_device(dir, "full", 7));
        BOOST_REQUIRE(::symlink("null", dir.file("link_to_null").c_str()) == 0);
    }
    BOOST_REQUIRE(::mkfifo(dir.file("fifo").c_str(), 0600) == 0);
    write_file(dir.file("real.jsonl"), "old\n");
    BOOST_REQUIRE(::symlink("real.jsonl", dir.file("link_to_real").c_str()) == 0);
    ::mkdir(dir.file("d").c_str(), 0755);

    // The reference: the same run to a regular file.
    ProcessResult ref = run_process(gen("7", "5", {"--output", dir.file("ref.jsonl")}), "", dir, 120);
    BOOST_REQUIRE(ref.exited && ref.code == 0);
    const std::string expected = slurp_file(dir.file("ref.jsonl"));
    BOOST_REQUIRE(!expected.empty());

    if (nodes) {
        ProcessResult r = run_process(gen("7", "5", {"--output", dir.file("null"), "--manifest", dir.file("null")}),
                                      "", dir, 120);
        BOOST_TEST((r.exited && r.code == 0), describe(r) << " " << r.err);
        r = run_process(gen("7", "5", {"--output", dir.file("link_to_null")}), "", dir, 120);
        BOOST_TEST((r.exited && r.code == 0), describe(r) << " " << r.err);
        // No default manifest beside a device (it would be a regular file in /dev for /dev/null).
        BOOST_TEST(!file_exists(dir.file("link_to_null.manifest.json")));
        BOOST_TEST(!file_exists(dir.file("null.manifest.json")));
        r = run_process(gen("7", "5", {"--output", dir.file("full")}), "", dir, 120);
        BOOST_TEST((r.exited && r.code == 1), "--output full: " << describe(r));
        BOOST_TEST(r.err.find(dir.file("full")) != std::string::npos, r.err);
        r = run_process(gen("7", "5", {"--output", dir.file("ok.jsonl"), "--manifest", dir.file("full")}), "", dir, 120);
        BOOST_TEST((r.exited && r.code == 1), "--manifest full: " << describe(r));
        BOOST_TEST(r.err.find(dir.file("full")) != std::string::npos, r.err);
        r = run_process(gen("7", "5", {"--manifest", dir.file("full")}), "", dir, 120);  // data to stdout
        BOOST_TEST((r.exited && r.code == 1), "stdout + --manifest full: " << describe(r));
        BOOST_TEST(file_type(dir.file("null")) == S_IFCHR);
        BOOST_TEST(file_type(dir.file("full")) == S_IFCHR);
        BOOST_TEST(file_type(dir.file("link_to_null")) == S_IFLNK);
        BOOST_TEST(link_text(dir.file("link_to_null")) == "null");
    }
    {
        std::string got;
        ProcessResult r = run_with_fifo_reader(gen("7", "5", {"--output", dir.file("fifo"), "--manifest",
                                                              dir.file("fifo.manifest.json")}),
                                               dir.file("fifo"), dir, got);
        BOOST_TEST((r.exited && r.code == 0), describe(r) << " " << r.err);
        BOOST_TEST(got == expected, "the FIFO's reader did not get the dataset");
        BOOST_TEST(file_type(dir.file("fifo")) == S_IFIFO);
        std::string mgot;
        r = run_with_fifo_reader(gen("7", "5", {"--output", dir.file("m.jsonl"), "--manifest", dir.file("fifo")}),
                                 dir.file("fifo"), dir, mgot);
        BOOST_TEST((r.exited && r.code == 0), describe(r) << " " << r.err);
        BOOST_TEST(mgot.find("\"checksum\"") != std::string::npos, "the FIFO's reader did not get the manifest");
        BOOST_TEST(file_type(dir.file("fifo")) == S_IFIFO);
    }
    {
        ProcessResult r = run_process(gen("7", "5", {"--output", dir.file("link_to_real")}), "", dir, 120);
        BOOST_TEST((r.exited && r.code == 0), describe(r) << " " << r.err);
        BOOST_TEST(file_type(dir.file("link_to_real")) == S_IFLNK);
        BOOST_TEST(link_text(dir.file("link_to_real")) == "real.jsonl");
        BOOST_TEST(slurp_file(dir.file("real.jsonl")) == expected);
    }
    {
        ProcessResult r = run_process(gen("7", "5", {"--output", dir.file("d")}), "", dir, 120);
        BOOST_TEST((r.exited && r.code == 1), "--output DIR: " << describe(r));
        BOOST_TEST(r.err.find(dir.file("d")) != std::string::npos, r.err);
        BOOST_TEST(r.err.find("directory") != std::string::npos, r.err);
        BOOST_TEST(file_type(dir.file("d")) == S_IFDIR);
        r = run_process(gen("7", "5", {"--output", dir.file("ok2.jsonl"), "--manifest", dir.file("d")}), "", dir, 120);
        BOOST_TEST((r.exited && r.code == 1), "--manifest DIR: " << describe(r));
        BOOST_TEST(r.err.find(dir.file("d")) != std::string::npos, r.err);
        BOOST_TEST(extra_entries(dir.file("d"), {}).empty());
    }
    // No temporaries anywhere.
    for (const auto& n : extra_entries(dir.path, {}))
        BOOST_TEST((n.empty() || n[0] != '.'), "temporary left behind: " << n);
}

BOOST_AUTO_TEST_CASE(cli_concurrent_generate_publishes_one_complete_run) {
    TempDir dir("outputs");
    const std::string count = "20000";  // about a second per run: the two overlap
    const std::string ref1 = dir.file("ref1.jsonl"), ref2 = dir.file("ref2.jsonl");
    ProcessResult r1 = run_process(gen("1", count, {"--output", ref1}), "", dir, 300);
    ProcessResult r2 = run_process(gen("2", count, {"--output", ref2}), "", dir, 300);
    BOOST_REQUIRE((r1.exited && r1.code == 0 && r2.exited && r2.code == 0));
    const std::string a = slurp_file(ref1), b = slurp_file(ref2);
    BOOST_REQUIRE(a != b);
    for (int round = 0; round < 3; ++round) {
        BOOST_TEST_CONTEXT("round " << round) {
            const std::string out = dir.file("shared.jsonl");
            ::unlink(out.c_str());
            pid_t p1 = spawn(gen("1", count, {"--output", out}), "", dir.file("o1"), dir.file("e1"));
            pid_t p2 = spawn(gen("2", count, {"--output", out}), "", dir.file("o2"), dir.file("e2"));
            BOOST_REQUIRE((p1 > 0 && p2 > 0));
            ProcessResult w1, w2;
            wait_with_deadline(p1, 300, w1);
            wait_with_deadline(p2, 300, w2);
            BOOST_TEST((w1.exited && w1.code == 0), describe(w1) << " " << slurp_file(dir.file("e1")));
            BOOST_TEST((w2.exited && w2.code == 0), describe(w2) << " " << slurp_file(dir.file("e2")));
            const std::string got = slurp_file(out);
            BOOST_TEST((got == a || got == b), "the published file is neither run's complete output ("
                                                   << got.size() << " bytes)");
            ProcessResult v = run_process({ALHAZEN_CLI_PATH, "verify", "--check-manifest", out + ".manifest.json"}, "",
                                          dir, 120);
            BOOST_TEST((v.exited && v.code == 0), "the manifest does not match the data: " << describe(v) << "\n"
                                                                                            << v.out << v.err);
            for (const auto& n : extra_entries(dir.path, {}))
                BOOST_TEST((n.empty() || n[0] != '.'), "temporary left behind: " << n);
        }
    }
}

BOOST_AUTO_TEST_CASE(cli_write_errors_on_every_command) {
    TempDir dir("outputs");
    if (!is_root_able_to_mknod(dir)) {
        BOOST_TEST_MESSAGE("mknod not permitted (not root): write-error cases skipped");
        return;
    }
    BOOST_REQUIRE(make_char_device(dir, "full", 7));
    const std::string full = dir.file("full");
    // A small input and a small dataset, written first to regular files.
    write_file(dir.file("in.txt"), "2 0 0 0 2 0\n3 0 0 -2 0.5 0\n");
    ProcessResult g = run_process(gen("3", "2", {"--output", dir.file("d.jsonl")}), "", dir, 120);
    BOOST_REQUIRE((g.exited && g.code == 0));
    const std::string A = ALHAZEN_CLI_PATH;
    const std::vector<std::vector<std::string>> to_stdout = {
        {A, "solve", dir.file("in.txt")},
        {A, "classify", dir.file("in.txt")},
        gen("3", "2", {}),
        {A, "verify", dir.file("d.jsonl"), "--implementation", "fast"},
        {A, "verify", "--check-manifest", dir.file("d.jsonl.manifest.json")},
        {A, "plot", "query", "--S", "2,0,0", "--L", "0,2,0"},
        {A, "plot", "map", "--L", "3,0,0", "--grid", "4x3"},
        {A, "bench", "--count", "1", "--exact-count", "1", "--reps", "1", "--families", "generic"},
        {A, "--help"},
    };
    for (const auto& argv : to_stdout) {
        BOOST_TEST_CONTEXT(argv[1] << (argv.size() > 2 ? " " + argv[2] : "") << " > full device") {
            pid_t pid = spawn(argv, "", full, dir.file("err"));
            BOOST_REQUIRE(pid > 0);
            ProcessResult r;
            wait_with_deadline(pid, 300, r);
            r.err = slurp_file(dir.file("err"));
            BOOST_TEST((r.exited && r.code == 1), describe(r) << "; stderr: " << r.err);
            BOOST_TEST(r.err.find("write") != std::string::npos, "no write error reported: " << r.err);
            BOOST_TEST(r.err.find("standard output") != std::string::npos, r.err);
        }
    }
    const std::vector<std::vector<std::string>> to_output = {
        {A, "solve", dir.file("in.txt"), "--output", full},
        {A, "plot", "query", "--S", "2,0,0", "--L", "0,2,0", "--output", full},
        {A, "bench", "--count", "1", "--exact-count", "1", "--reps", "1", "--families", "generic", "--output", full},
    };
    for (const auto& argv : to_output) {
        BOOST_TEST_CONTEXT(argv[1] << " --output full device") {
            ProcessResult r = run_process(argv, "", dir, 300);
            BOOST_TEST((r.exited && r.code == 1), describe(r) << "; stderr: " << r.err);
            BOOST_TEST(r.err.find(full) != std::string::npos, r.err);
        }
    }
    BOOST_TEST(file_type(full) == S_IFCHR);
}
