// alhazen._core — the pybind11 extension behind the Python package `alhazen`
// (docs/python.md).
//
// Every function takes and returns whole NumPy arrays: the inputs are
// contiguous float64 arrays (or fixed-width byte-string arrays of exact
// text) that the Python layer (python/alhazen/__init__.py) has already
// broadcast to n rows, and the outputs are allocated here and filled in C++
// with the GIL released; no Python object is created per element except the
// optional enclosure texts.  Batches go through the library's worker pool
// (solve_batch, parallel::parallel_for).  Degenerate cases: n == 0 gives
// empty arrays; a record whose solve failed (Result::error) gets status 255
// and its message in the `errors` list, every other record its answer; a
// library exception (std::invalid_argument: bad bits, a NaN input, an
// unparsable text) becomes ValueError with the library's message, naming the
// record; the fast path has no enclosures (lo/hi NaN, exact false).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <gmp.h>
#include <mpfr.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "alhazen/alhazen.hpp"
#include "core/parallel.hpp"
#include "datasets/dataset_record.hpp"
#include "datasets/families.hpp"
#include "datasets/generate.hpp"
#include "datasets/verify.hpp"
#include "datasets/verify_io.hpp"

#include <fstream>

namespace py = pybind11;

namespace {

using namespace alhazen;

using F64In = py::array_t<double, py::array::c_style | py::array::forcecast>;

constexpr std::uint8_t status_error = 255;
constexpr double nan_v = std::numeric_limits<double>::quiet_NaN();

int hex_digit(char c) noexcept {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

// The fast case of outward(): a hexadecimal float whose directed rounding is
// a normal double (or zero).  Returns false (caller falls back to MPFR) for
// any other text, a subnormal or an overflowing result.  The first 15 or 16
// significant hex digits are kept exactly in m, the rest only as a sticky
// bit, so the rounding is exact.
bool hex_outward(const std::string& t, bool up, double& out) noexcept {
    const char* p = t.c_str();
    bool neg = false;
    if (*p == '-' || *p == '+') neg = *p++ == '-';
    if (p[0] != '0' || (p[1] != 'x' && p[1] != 'X')) return false;
    p += 2;
    std::uint64_t m = 0;
    long shift = 0;
    bool sticky = false, any = false, dot = false;
    for (;; ++p) {
        if (*p == '.') {
            if (dot) return false;
            dot = true;
            continue;
        }
        const int v = hex_digit(*p);
        if (v < 0) break;
        any = true;
        if (m >> 59) {
            sticky = sticky || v != 0;
            if (!dot) shift += 4;
        } else {
            m = m * 16 + static_cast<std::uint64_t>(v);
            if (dot) shift -= 4;
        }
    }
    if (!any) return false;
    long e = 0;
    if (*p == 'p' || *p == 'P') {
        ++p;
        bool eneg = false;
        if (*p == '-' || *p == '+') eneg = *p++ == '-';
        if (*p < '0' || *p > '9') return false;
        for (; *p >= '0' && *p <= '9'; ++p) {
            e = e * 10 + (*p - '0');
            if (e > 10000000) return false;
        }
        if (eneg) e = -e;
    }
    if (*p) return false;
    if (m == 0) {
        if (sticky) return false;
        out = 0.0;
        return true;
    }
    const bool away = up != neg;  // round the magnitude up
    int nb = 64 - __builtin_clzll(m);
    int drop = nb > 53 ? nb - 53 : 0;
    std::uint64_t q = m >> drop;
    const bool inexact = sticky || (drop > 0 && (m & ((std::uint64_t{1} << drop) - 1)) != 0);
    if (inexact && away) {
        ++q;
        if (q >> 53) {
            q >>= 1;
            ++drop;
        }
    }
    const long exp2 = shift + e + drop;
    const long top = exp2 + (64 - __builtin_clzll(q)) - 1;
    if (top < -1022 || top > 1023) return false;
    const double mag = std::ldexp(static_cast<double>(q), static_cast<int>(exp2));
    out = neg ? -mag : mag;
    return true;
}

// Returns `text` (an exact enclosure endpoint: hex float, decimal integer or
// p/q) rounded to binary64 in direction `rnd` (MPFR_RNDD or MPFR_RNDU):
// guaranteed <= (RNDD) or >= (RNDU) the exact value.  Directed roundings
// compose, so rounding to 53 bits and then to the (coarser) subnormal grid
// is still the directed rounding.
double outward(const std::string& text, mpfr_rnd_t rnd) {
    double fast = 0;
    if (hex_outward(text, rnd == MPFR_RNDU, fast)) return fast;
    mpfr_t x;
    mpfr_init2(x, 53);
    int bad = 0;
    const std::size_t slash = text.find('/');
    if (slash == std::string::npos) {
        char* end = nullptr;
        mpfr_strtofr(x, text.c_str(), &end, 0, rnd);
        bad = (end == text.c_str() || *end != '\0');
    } else {
        mpq_t q;
        mpq_init(q);
        bad = mpq_set_str(q, text.c_str(), 10) != 0;
        if (!bad) {
            mpq_canonicalize(q);
            mpfr_set_q(x, q, rnd);
        }
        mpq_clear(q);
    }
    const double d = bad ? nan_v : mpfr_get_d(x, rnd);
    mpfr_clear(x);
    if (bad) throw std::logic_error("unparsable enclosure endpoint '" + text + "'");
    return d;
}

// Checks that `a` is a C-contiguous float64 array of shape (n, 3) (cols 3)
// or (n,) (cols 1) and returns its data.
const double* rows(const F64In& a, py::ssize_t n, py::ssize_t cols, const char* name) {
    const bool ok = cols == 1 ? (a.ndim() == 1 && a.shape(0) == n)
                              : (a.ndim() == 2 && a.shape(0) == n && a.shape(1) == cols);
    if (!ok) throw std::invalid_argument(std::string(name) + " must have shape (" + std::to_string(n) +
                                         (cols == 1 ? ",)" : ", 3)") + " after broadcasting");
    return a.data();
}

std::vector<Query> double_queries(const F64In& s, const F64In& l, const F64In& c, const F64In& r) {
    const py::ssize_t n = s.ndim() == 2 ? s.shape(0) : -1;
    const double* ps = rows(s, n, 3, "S");
    const double* pl = rows(l, n, 3, "L");
    const double* pc = rows(c, n, 3, "center");
    const double* pr = rows(r, n, 1, "radius");
    py::gil_scoped_release nogil;
    std::vector<Query> qs(static_cast<std::size_t>(n));
    parallel::parallel_for(qs.size(), parallel::resolve_threads(0, qs.size() / 4096 + 1), [&](std::size_t i, unsigned) {
        Query& q = qs[i];
        for (std::size_t k = 0; k < 3; ++k) {
            q.s[k] = Number(ps[3 * i + k]);
            q.l[k] = Number(pl[3 * i + k]);
            q.center[k] = Number(pc[3 * i + k]);
        }
        q.radius = Number(pr[i]);
    });
    return qs;
}

// `fields`: a C-contiguous array of fixed-width byte strings (dtype 'S') of
// shape (n, 10): sx sy sz lx ly lz cx cy cz r.  Parse errors name the record
// (0-based row) and the field.
std::vector<Query> text_queries(const py::array& fields, NumberMode mode) {
    if (fields.dtype().kind() != 'S' || fields.ndim() != 2 || fields.shape(1) != 10 ||
        !(fields.flags() & py::array::c_style))
        throw std::invalid_argument("text fields must be a C-contiguous (n, 10) bytes array");
    const std::size_t n = static_cast<std::size_t>(fields.shape(0));
    const std::size_t w = static_cast<std::size_t>(fields.itemsize());
    const char* base = static_cast<const char*>(fields.data());
    std::vector<Query> qs(n);
    py::gil_scoped_release nogil;
    for (std::size_t i = 0; i < n; ++i) {
        Number* slot[10] = {&qs[i].s[0], &qs[i].s[1], &qs[i].s[2], &qs[i].l[0], &qs[i].l[1],
                            &qs[i].l[2], &qs[i].center[0], &qs[i].center[1], &qs[i].center[2], &qs[i].radius};
        for (std::size_t f = 0; f < 10; ++f) {
            const char* p = base + (i * 10 + f) * w;
            const std::size_t len = strnlen(p, w);
            NumberParse np = parse_number(std::string_view(p, len), mode);
            if (!np.ok)
                throw std::invalid_argument("record " + std::to_string(i) + ": field " + input_field_names[f] +
                                            ": " + np.error);
            *slot[f] = np.value;
        }
    }
    return qs;
}

Path parse_path(const std::string& p) {
    if (p == "certified") return Path::certified;
    if (p == "exact") return Path::exact;
    if (p == "fast") return Path::fast;
    throw std::invalid_argument("path must be 'certified', 'exact' or 'fast', not '" + p + "'");
}

NumberMode parse_mode(const std::string& m) {
    if (m == "exact") return NumberMode::exact;
    if (m == "double") return NumberMode::binary64;
    throw std::invalid_argument("numbers must be 'exact' or 'double', not '" + m + "'");
}

template <class T>
py::array_t<T> make(std::size_t n, std::size_t cols) {
    if (cols == 0) return py::array_t<T>(std::vector<py::ssize_t>{static_cast<py::ssize_t>(n)});
    return py::array_t<T>(std::vector<py::ssize_t>{static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(cols)});
}

// Makes `r` the failed answer of record i (call only inside a catch block):
// nothing but its error, the reason parallel::failure_reason() gives (as
// solve_batch records it), also appended to `errors`.
void record_failure(Result& r, std::size_t i, std::vector<std::pair<std::size_t, std::string>>& errors) noexcept {
    r = Result();
    try {
        r.error = parallel::failure_reason();
    } catch (...) {
        r.error = "out of memory";
    }
    try {
        errors.emplace_back(i, r.error);
    } catch (...) {
    }
}

// Solves n queries, query(i) giving record i, and writes each answer
// straight into new NumPy arrays: the loop of solve_batch (parallel_for
// over solve(), a record whose solve throws gets its error, every other
// record its answer, the answers identical for any thread count) without
// the intermediate std::vector<Result>.  Throws std::invalid_argument,
// before any work, when bits is outside [1, max_bits].  Returns the dict
// behind alhazen.SolveResult.
template <class QueryAt>
py::dict solve_into(std::size_t n, const QueryAt& query, const std::string& path, int bits, unsigned threads,
                    bool want_text) {
    const Path p = parse_path(path);
    if (bits < 1 || bits > max_bits)
        throw std::invalid_argument("bits must be in [1, " + std::to_string(max_bits) + "], not " + std::to_string(bits));
    SolveOptions opt;
    opt.bits = bits;
    opt.want_enclosure = true;
    auto status = make<std::uint8_t>(n, 0);
    auto flags = make<std::uint16_t>(n, 0);
    auto nn = make<double>(n, 3);
    auto lo = make<double>(n, 3);
    auto hi = make<double>(n, 3);
    auto exact = make<bool>(n, 0);
    std::uint8_t* ps = status.mutable_data();
    std::uint16_t* pf = flags.mutable_data();
    double* pn = nn.mutable_data();
    double* plo = lo.mutable_data();
    double* phi = hi.mutable_data();
    bool* pe = exact.mutable_data();
    std::vector<std::array<Enclosure, 3>> texts(want_text ? n : 0);
    const unsigned t = parallel::resolve_threads(threads, n);
    std::vector<std::vector<std::pair<std::size_t, std::string>>> errors(t);
    {
        py::gil_scoped_release nogil;
        parallel::parallel_for(n, t, [&](std::size_t i, unsigned w) {
            Result r;
            try {
                r = solve(query(i), p, opt);
                for (std::size_t k = 0; k < 3; ++k) {
                    const bool enc = r.classification.status == Status::reflects && !r.enclosure[k].lo.empty();
                    plo[3 * i + k] = enc ? outward(r.enclosure[k].lo, MPFR_RNDD) : nan_v;
                    phi[3 * i + k] = enc ? outward(r.enclosure[k].hi, MPFR_RNDU) : nan_v;
                }
            } catch (...) {
                record_failure(r, i, errors[w]);
            }
            const bool ok = r.error.empty();
            const bool refl = ok && r.classification.status == Status::reflects;
            ps[i] = ok ? static_cast<std::uint8_t>(r.classification.status) : status_error;
            pf[i] = ok ? r.classification.flags.bits : 0;
            pe[i] = refl && r.n_exact;
            for (std::size_t k = 0; k < 3; ++k) {
                pn[3 * i + k] = refl ? r.n[k] : nan_v;
                if (!refl) plo[3 * i + k] = phi[3 * i + k] = nan_v;
            }
            if (want_text && refl) texts[i] = std::move(r.enclosure);
        });
    }
    std::vector<std::pair<std::size_t, std::string>> all;
    for (auto& e : errors) all.insert(all.end(), e.begin(), e.end());
    std::sort(all.begin(), all.end());
    py::list err_list;
    for (const auto& e : all) err_list.append(py::make_tuple(e.first, e.second));
    py::dict d;
    d["status"] = status;
    d["flags"] = flags;
    d["n"] = nn;
    d["lo"] = lo;
    d["hi"] = hi;
    d["exact"] = exact;
    d["errors"] = err_list;
    if (want_text) {
        py::array text(py::dtype("O"), std::vector<py::ssize_t>{static_cast<py::ssize_t>(n), 3, 2});
        auto tx = text.mutable_unchecked<py::object, 3>();
        for (std::size_t i = 0; i < n; ++i)
            for (py::ssize_t k = 0; k < 3; ++k) {
                const Enclosure& e = texts[i][static_cast<std::size_t>(k)];
                const bool has = ps[i] == static_cast<std::uint8_t>(Status::reflects);
                const auto ii = static_cast<py::ssize_t>(i);
                tx(ii, k, 0) = has ? py::object(py::str(e.lo.text())) : py::object(py::none());
                tx(ii, k, 1) = has ? py::object(py::str(e.hi.text())) : py::object(py::none());
            }
        d["enclosure_text"] = text;
    }
    return d;
}

py::dict solve_queries(const std::vector<Query>& qs, const std::string& path, int bits, unsigned threads,
                       bool want_text) {
    return solve_into(qs.size(), [&qs](std::size_t i) -> const Query& { return qs[i]; }, path, bits, threads, want_text);
}

py::dict solve_double(const F64In& s, const F64In& l, const F64In& c, const F64In& r, const std::string& path,
                      int bits, unsigned threads, bool want_text) {
    const py::ssize_t n = s.ndim() == 2 ? s.shape(0) : -1;
    const double* ps = rows(s, n, 3, "S");
    const double* pl = rows(l, n, 3, "L");
    const double* pc = rows(c, n, 3, "center");
    const double* pr = rows(r, n, 1, "radius");
    auto query = [=](std::size_t i) {
        Query q;
        for (std::size_t k = 0; k < 3; ++k) {
            q.s[k] = Number(ps[3 * i + k]);
            q.l[k] = Number(pl[3 * i + k]);
            q.center[k] = Number(pc[3 * i + k]);
        }
        q.radius = Number(pr[i]);
        return q;
    };
    return solve_into(static_cast<std::size_t>(n), query, path, bits, threads, want_text);
}

py::dict solve_text(const py::array& fields, const std::string& numbers, const std::string& path, int bits,
                    unsigned threads, bool want_text) {
    return solve_queries(text_queries(fields, parse_mode(numbers)), path, bits, threads, want_text);
}

py::dict classify_queries(const std::vector<Query>& qs, unsigned threads) {
    const std::size_t n = qs.size();
    auto status = make<std::uint8_t>(n, 0);
    auto flags = make<std::uint16_t>(n, 0);
    std::uint8_t* ps = status.mutable_data();
    std::uint16_t* pf = flags.mutable_data();
    {
        py::gil_scoped_release nogil;
        parallel::parallel_for(n, parallel::resolve_threads(threads, n), [&](std::size_t i, unsigned) {
            const Classification c = classify(qs[i]);
            ps[i] = static_cast<std::uint8_t>(c.status);
            pf[i] = c.flags.bits;
        });
    }
    py::dict d;
    d["status"] = status;
    d["flags"] = flags;
    return d;
}

// Times solve_batch alone on the given double queries (the C++ side of the
// NumPy-vs-C++ benchmark): returns the wall seconds of the solve_batch call.
double time_solve_batch(const F64In& s, const F64In& l, const F64In& c, const F64In& r, const std::string& path,
                        int bits, unsigned threads) {
    std::vector<Query> qs = double_queries(s, l, c, r);
    const Path p = parse_path(path);
    SolveOptions opt;
    opt.bits = bits;
    py::gil_scoped_release nogil;
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<Result> res = solve_batch(qs, p, opt, threads);
    const auto t1 = std::chrono::steady_clock::now();
    if (res.size() != qs.size()) throw std::logic_error("solve_batch returned a wrong count");
    return std::chrono::duration<double>(t1 - t0).count();
}

std::vector<datasets::Family> families_of(const std::string& list) {
    std::vector<datasets::Family> fams;
    std::string err;
    if (!datasets::parse_family_list(list, fams, err)) throw std::invalid_argument("families: " + err);
    if (fams.empty()) fams = datasets::all_families();
    return fams;
}

// Generates shard k of n of the dataset (families, count, seed) as arrays:
// the same records, in the same order, as `alhazen generate`.
py::dict generate_arrays(const std::string& families, std::uint64_t count, std::uint64_t seed, std::uint64_t shard_k,
                         std::uint64_t shard_n, const std::string& path, int bits, unsigned threads) {
    const std::vector<datasets::Family> fams = families_of(families);
    // The arrays describe spheres (center, radius): an ellipsoid family's records (schema 2,
    // docs/datasets.md) are written by generate_file / `alhazen generate` only.
    for (datasets::Family f : fams)
        if (datasets::is_ellipsoid_family(f))
            throw std::invalid_argument(std::string("families: ") + datasets::family_name(f) +
                                        " is an ellipsoid family: use generate_file (JSONL, schema 2)");
    if (count == 0) throw std::invalid_argument("count must be at least 1");
    if (shard_n == 0 || shard_k == 0 || shard_k > shard_n)
        throw std::invalid_argument("shard must be (k, n) with 1 <= k <= n");
    const Path p = parse_path(path);
    if (p == Path::fast) throw std::invalid_argument("generate takes path 'certified' or 'exact'");
    const std::uint64_t total = count * fams.size();
    if (total / fams.size() != count) throw std::invalid_argument("count is too large");
    std::uint64_t first = 0, end = 0;
    datasets::shard_range(total, shard_k, shard_n, first, end);
    const std::size_t m = static_cast<std::size_t>(end - first);
    auto index = make<std::uint64_t>(m, 0);
    auto family = make<std::uint8_t>(m, 0);
    auto family_index = make<std::uint64_t>(m, 0);
    auto s = make<double>(m, 3);
    auto l = make<double>(m, 3);
    auto c = make<double>(m, 3);
    auto r = make<double>(m, 0);
    std::uint64_t* pidx = index.mutable_data();
    std::uint8_t* pfam = family.mutable_data();
    std::uint64_t* pfi = family_index.mutable_data();
    double* ps = s.mutable_data();
    double* pl = l.mutable_data();
    double* pc = c.mutable_data();
    double* pr = r.mutable_data();
    std::vector<Query> qs(m);
    {
        py::gil_scoped_release nogil;
        parallel::parallel_for(m, parallel::resolve_threads(threads, m / 64 + 1), [&](std::size_t j, unsigned) {
            const std::uint64_t g = first + j;
            const datasets::Family f = fams[static_cast<std::size_t>(g / count)];
            const std::uint64_t i = g % count;
            const DoubleQuery dq = datasets::make_case(f, seed, i);
            pidx[j] = g;
            pfam[j] = static_cast<std::uint8_t>(f);
            pfi[j] = i;
            for (int k = 0; k < 3; ++k) {
                ps[3 * j + k] = dq.s[k];
                pl[3 * j + k] = dq.l[k];
                pc[3 * j + k] = dq.center[k];
            }
            pr[j] = dq.radius;
            qs[j] = to_query(dq);
        });
    }
    py::dict d = solve_queries(qs, path, bits, threads, false);
    d["index"] = index;
    d["family"] = family;
    d["family_index"] = family_index;
    d["S"] = s;
    d["L"] = l;
    d["center"] = c;
    d["radius"] = r;
    return d;
}

// Writes shard k of n to `out_path` with the library's generator (the
// bytes `alhazen generate --shard k/n` writes) and returns its summary.
py::dict generate_file(const std::string& out_path, const std::string& families, std::uint64_t count,
                       std::uint64_t seed, std::uint64_t shard_k, std::uint64_t shard_n, const std::string& format,
                       const std::string& path, int bits, unsigned threads) {
    datasets::GenerateOptions opt;
    opt.families = families_of(families);
    opt.count = count;
    opt.seed = seed;
    opt.shard_k = shard_k;
    opt.shard_n = shard_n;
    if (format == "jsonl") opt.format = datasets::DataFormat::jsonl;
    else if (format == "csv") opt.format = datasets::DataFormat::csv;
    else throw std::invalid_argument("format must be 'jsonl' or 'csv', not '" + format + "'");
    opt.path = parse_path(path);
    if (opt.path == Path::fast) throw std::invalid_argument("generate takes path 'certified' or 'exact'");
    opt.solve.bits = bits;
    opt.threads = threads;
    if (count == 0) throw std::invalid_argument("count must be at least 1");
    if (shard_n == 0 || shard_k == 0 || shard_k > shard_n)
        throw std::invalid_argument("shard must be (k, n) with 1 <= k <= n");
    const std::string tmp = out_path + ".tmp";
    datasets::GenerateSummary sum;
    {
        py::gil_scoped_release nogil;
        std::FILE* f = std::fopen(tmp.c_str(), "wb");
        if (!f) throw std::runtime_error("cannot open '" + tmp + "' for writing: " + std::strerror(errno));
        try {
            sum = datasets::generate(opt, f);
        } catch (...) {
            std::fclose(f);
            std::remove(tmp.c_str());
            throw;
        }
        const bool bad = std::fflush(f) != 0 || std::ferror(f) || sum.write_failed;
        const bool close_bad = std::fclose(f) != 0;
        if (bad || close_bad) {
            std::remove(tmp.c_str());
            throw std::runtime_error("write error on '" + out_path + "'");
        }
        if (std::rename(tmp.c_str(), out_path.c_str()) != 0) {
            std::remove(tmp.c_str());
            throw std::runtime_error("cannot rename '" + tmp + "' to '" + out_path + "': " + std::strerror(errno));
        }
    }
    py::dict d;
    d["path"] = out_path;
    d["first"] = sum.first;
    d["end"] = sum.end;
    d["total_records"] = sum.total_records;
    d["bytes"] = sum.bytes;
    d["checksum"] = sum.checksum;
    d["errors"] = sum.errors;
    return d;
}

// Verifies answers (status codes 0..2 or 3 = none; N rows) given in dataset
// order for every non-error record of `dataset`; returns the JSON report
// text of `alhazen verify --report-json` for implementation `name`.
std::string verify_arrays(const std::string& dataset, const py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>& status,
                          const F64In& n, const std::string& name, std::uint64_t max_ulps,
                          std::uint64_t max_misclassified) {
    if (status.ndim() != 1) throw std::invalid_argument("status must be one-dimensional");
    const std::size_t m = static_cast<std::size_t>(status.shape(0));
    const double* pn = rows(n, status.shape(0), 3, "n");
    const std::uint8_t* ps = status.data();
    py::gil_scoped_release nogil;
    std::ifstream in(dataset, std::ios::binary);
    if (!in) throw std::invalid_argument("cannot open dataset '" + dataset + "'");
    datasets::VerifyOptions vopt;
    vopt.max_ulps = max_ulps;
    vopt.max_misclassified = max_misclassified;
    datasets::Verifier v(vopt);
    datasets::DatasetReader reader(in);
    datasets::DatasetRecord rec;
    std::string line, err;
    bool ok = true;
    std::size_t j = 0;
    std::uint64_t records = 0;
    while (reader.next(rec, line, ok, err)) {
        if (!ok) throw std::invalid_argument(err);
        ++records;
        if (rec.error) {
            v.add_dataset_error();
            continue;
        }
        datasets::Answer a;
        if (j < m) {
            switch (ps[j]) {
            case 0: a.kind = datasets::Answer::Kind::reflects; break;
            case 1: a.kind = datasets::Answer::Kind::shadowed; break;
            case 2: a.kind = datasets::Answer::Kind::invalid; break;
            case 3: a.kind = datasets::Answer::Kind::none; break;
            default: a.kind = datasets::Answer::Kind::unparsable; break;
            }
            for (int k = 0; k < 3; ++k) a.n[k] = pn[3 * j + k];
            a.text = datasets::answer_text(a.kind, a.n);
        }
        ++j;
        v.add(rec, reader.record_json(line), a);
    }
    if (records == 0) throw std::invalid_argument("dataset '" + dataset + "' has no records");
    if (j != m)
        throw std::invalid_argument("the dataset has " + std::to_string(j) + " records with answers, but " +
                                    std::to_string(m) + " answers were given");
    return v.json_report(name);
}

}  // namespace

PYBIND11_MODULE(_core, m) {
    m.doc() = "alhazen C++ core (use the `alhazen` package, not this module)";
    m.def("version", []() { return std::string(alhazen::version()); }, "Returns the library version.");
    m.def("solve_double", &solve_double, py::arg("S"), py::arg("L"), py::arg("center"), py::arg("radius"),
          py::arg("path"), py::arg("bits"), py::arg("threads"), py::arg("want_text"),
          "Solves contiguous (n,3) S, L, center and (n,) radius float64 arrays (see alhazen.solve).");
    m.def("solve_text", &solve_text, py::arg("fields"), py::arg("numbers"), py::arg("path"), py::arg("bits"),
          py::arg("threads"), py::arg("want_text"),
          "Solves an (n,10) bytes array of exact number texts read in mode numbers (see alhazen.solve).");
    m.def("classify_double", [](const F64In& s, const F64In& l, const F64In& c, const F64In& r, unsigned threads) {
        return classify_queries(double_queries(s, l, c, r), threads);
    }, "Classifies float64 queries (see alhazen.classify).");
    m.def("classify_text", [](const py::array& fields, const std::string& numbers, unsigned threads) {
        return classify_queries(text_queries(fields, parse_mode(numbers)), threads);
    }, "Classifies text queries (see alhazen.classify).");
    m.def("time_solve_batch", &time_solve_batch,
          "Returns the wall seconds of solve_batch alone on these float64 queries (bench/python_vs_cpp.py).");
    m.def("generate_arrays", &generate_arrays, "Returns a dataset shard as arrays (see alhazen.generate).");
    m.def("generate_file", &generate_file, "Writes a dataset shard to a file (see alhazen.generate_file).");
    m.def("verify_arrays", &verify_arrays, "Returns the JSON report text of verifying answers (see alhazen.verify).");
    py::list fams;
    for (datasets::Family f : datasets::all_families()) fams.append(py::str(datasets::family_name(f)));
    m.attr("FAMILIES") = py::tuple(fams);
    py::list flags;
    for (Flag f : all_flags) flags.append(py::make_tuple(static_cast<unsigned>(f), std::string(to_string(f))));
    m.attr("FLAGS") = py::tuple(flags);
    m.attr("MAX_BITS") = max_bits;
}
