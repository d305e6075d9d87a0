// Verification statistics and reports (verify.hpp; docs/datasets.md,
// "verify").  ulp distance: a finite double x maps to the integer
// o(x) = bits(x) for x >= +0 and o(x) = -(bits(x) with the sign cleared) for
// x <= -0, which is monotone and maps +0 and -0 to 0; the distance is
// |o(a) - o(b)|, computed in 128-bit arithmetic (it can exceed 2^63).
// Normwise error: sqrt(sum (a_i - n_i)^2) in long double with the
// differences scaled by their largest magnitude (no overflow, no underflow
// to 0), then / R * 2^53.
// JSON report (docs/datasets.md, "Report JSON"): plain nested objects, no
// JSON inside strings; every number finite; an infinite value (an infinite
// error, or "no limit") is the string "inf"; never null.
// Degenerate cases: non-finite answers (infinite error), records absent from
// the results (missing), unreadable answer lines (unparsable), families with
// no records (left out of the report), no record at all (FAIL: nothing was
// checked).
#include "datasets/verify.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cfloat>
#include <cstring>

#include "datasets/distance.hpp"
#include "datasets/verify_io.hpp"
#include "formats/json_writer.hpp"

namespace alhazen::datasets {

namespace {

std::size_t kind_index(Answer::Kind k) { return static_cast<std::size_t>(k); }

bool correct(Status cert, Answer::Kind k) {
    switch (k) {
        case Answer::Kind::reflects: return cert == Status::reflects;
        case Answer::Kind::shadowed: return cert == Status::shadowed;
        case Answer::Kind::invalid: return cert == Status::invalid;
        case Answer::Kind::none: return cert != Status::reflects;
        default: return false;
    }
}

// Exact below 10^7; above, two significant digits (the JSON report stays exact).
std::string ulps_text(std::uint64_t u) {
    if (u == UINT64_MAX) return "inf";
    if (u < 10000000) return std::to_string(u);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1e", static_cast<double>(u));
    return buf;
}

// A real for the text report: 4 significant digits, "inf" when infinite.
std::string real_text(double v) {
    if (std::isinf(v)) return "inf";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
}

// A real for the JSON report: the shortest decimal that reads back, or "inf".
std::string real_json(double v) {
    if (!std::isfinite(v)) return "\"inf\"";
    return formats::shortest_decimal(v);
}

std::string u64_json(std::uint64_t v) { return v == UINT64_MAX ? std::string("\"inf\"") : std::to_string(v); }

std::string coord_json(double v) {
    if (std::isnan(v)) return "\"nan\"";
    if (std::isinf(v)) return v > 0 ? "\"inf\"" : "\"-inf\"";
    return formats::json_quote(formats::hex_double(v));
}

std::string truncated(const std::string& t) { return t.size() <= 200 ? t : t.substr(0, 200) + "..."; }

std::string answer_json(const Answer& a) {
    std::string j = "{";
    if (a.line) j += "\"line\":" + std::to_string(a.line) + ",";
    j += "\"status\":" + formats::json_quote(to_string(a.kind));
    if (a.kind == Answer::Kind::reflects)
        j += ",\"n\":[" + coord_json(a.n[0]) + "," + coord_json(a.n[1]) + "," + coord_json(a.n[2]) + "]";
    if (a.kind == Answer::Kind::unparsable) j += ",\"text\":" + formats::json_quote(truncated(a.text));
    return j + "}";
}

std::string plural(std::uint64_t n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
}

void keep_worst(std::vector<WorstCase>& v, WorstCase c, std::size_t k) {
    if (k == 0) return;
    if (v.size() == k && c.ulps <= v.back().ulps) return;
    auto pos = std::upper_bound(v.begin(), v.end(), c.ulps,
                                [](std::uint64_t u, const WorstCase& w) { return u > w.ulps; });
    v.insert(pos, std::move(c));
    if (v.size() > k) v.pop_back();
}

}  // namespace

const char* to_string(Answer::Kind k) noexcept {
    switch (k) {
        case Answer::Kind::reflects: return "reflects";
        case Answer::Kind::shadowed: return "shadowed";
        case Answer::Kind::invalid: return "invalid";
        case Answer::Kind::none: return "none";
        case Answer::Kind::missing: return "missing";
        case Answer::Kind::unparsable: return "unparsable";
    }
    return "?";
}

double norm_ulps(const std::array<double, 3>& a, const std::array<double, 3>& n, double radius, double& abs_error) noexcept {
    long double d[3], m = 0;
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(a[i]) || !std::isfinite(n[i])) {
            abs_error = INFINITY;
            return INFINITY;
        }
        d[i] = std::fabs(static_cast<long double>(a[i]) - static_cast<long double>(n[i]));
        m = std::max(m, d[i]);
    }
    if (m == 0) {
        abs_error = 0;
        return 0;
    }
    long double s = 0;
    for (long double x : d) s += (x / m) * (x / m);
    const long double norm = m * std::sqrt(s);
    const long double rel = norm / static_cast<long double>(std::fabs(radius)) * 0x1p53L;
    auto cap = [](long double v) { return v >= static_cast<long double>(DBL_MAX) ? DBL_MAX : static_cast<double>(v); };
    abs_error = cap(norm);
    return radius == 0 || !std::isfinite(rel) ? DBL_MAX : cap(rel);
}

void UlpHistogram::add(std::uint64_t u) noexcept {
    ++count;
    max = std::max(max, u);
    if (u == UINT64_MAX) {
        ++infinite;
    } else if (u < exact_limit) {
        ++exact[u];
    } else {
        int k = 63;
        while (!(u >> k)) --k;
        ++log2[static_cast<std::size_t>(k)];
    }
}

std::uint64_t UlpHistogram::quantile(double q, bool& is_exact) const noexcept {
    is_exact = true;
    if (count == 0) return 0;
    auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count)));
    rank = std::clamp<std::uint64_t>(rank, 1, count);
    std::uint64_t seen = 0;
    for (std::size_t u = 0; u < exact_limit; ++u)
        if ((seen += exact[u]) >= rank) return u;
    is_exact = false;
    for (std::size_t k = 10; k < 64; ++k)
        if ((seen += log2[k]) >= rank) return std::uint64_t{1} << k;
    is_exact = true;  // the rank falls among the non-finite answers
    return UINT64_MAX;
}

FamilyReport& Verifier::family(Family f) {
    for (auto& r : fams_)
        if (r.family == f) return r;
    fams_.emplace_back();
    fams_.back().family = f;
    std::sort(fams_.begin(), fams_.end(), [](const FamilyReport& a, const FamilyReport& b) { return a.family < b.family; });
    for (auto& r : fams_)
        if (r.family == f) return r;
    return fams_.back();
}

void Verifier::add(const DatasetRecord& rec, std::string_view record_json, const Answer& a) {
    FamilyReport& fr = family(rec.key.family);
    ++fr.records;
    const Status cert = rec.classification.status;
    ++fr.confusion[static_cast<std::size_t>(cert)][kind_index(a.kind)];
    auto make_case = [&](std::uint64_t u, double nu, double err) {
        WorstCase w;
        w.ulps = u;
        w.norm_ulps = nu;
        w.error = err;
        w.record = std::string(record_json);
        // A built-in's answer carries no text (formatting it for every record would cost more
        // than checking it): the text is made here, for the kept cases only.
        const bool said = a.kind != Answer::Kind::missing && a.kind != Answer::Kind::unparsable;
        w.answer = a.kind == Answer::Kind::missing ? std::string("(none)")
                 : a.text.empty() && said           ? answer_text(a.kind, a.n)
                                                    : truncated(a.text);
        w.answer_json = answer_json(a);
        w.certified_status = to_string(cert);
        w.answer_status = to_string(a.kind);
        return w;
    };
    if (a.kind == Answer::Kind::missing) ++fr.missing;
    if (a.kind == Answer::Kind::unparsable) ++fr.unparsable;
    if (rec.undecided) ++fr.n_not_compared, ++n_not_compared_;  // the status is checked below, N cannot be
    if (!correct(cert, a.kind)) {
        if (a.kind != Answer::Kind::missing && a.kind != Answer::Kind::unparsable) ++fr.misclassified;
        if (fr.misclassified_cases.size() < opt_.worst) fr.misclassified_cases.push_back(make_case(0, 0, 0));
        return;
    }
    if (cert != Status::reflects || rec.undecided) return;
    std::uint64_t u = 0;
    for (int i = 0; i < 3; ++i) u = std::max(u, ulp_distance(a.n[i], rec.n[i]));
    double err = 0;
    const double nu = norm_ulps(a.n, rec.n, rec.query.radius, err);
    if (err != 0) err = distance_upper(a.n, rec.n);  // >= |a - n| (err is 0 only when a == n)
    fr.ulps.add(u);
    fr.norm.add(std::isinf(nu) ? UINT64_MAX
                : nu >= 0x1p64 ? UINT64_MAX - 1
                               : static_cast<std::uint64_t>(std::ceil(nu)));
    fr.max_norm_ulps = std::max(fr.max_norm_ulps, nu);
    fr.max_error = std::max(fr.max_error, err);
    if (u > opt_.max_ulps) ++fr.over_ulps;
    if (nu > opt_.max_norm_ulps) ++fr.over_norm_ulps;
    if (err > opt_.max_error && distance_exceeds(a.n, rec.n, opt_.max_error)) ++fr.over_error;  // exact decision
    // keep_worst would drop a case not above the last kept one: not made at all then.
    if ((u > 0 || nu > 0) && opt_.worst > 0 && (fr.worst.size() < opt_.worst || u > fr.worst.back().ulps))
        keep_worst(fr.worst, make_case(u, nu, err), opt_.worst);
}

void Verifier::set_match(const MatchStats& m) {
    have_match_ = true;
    m_lines_ = m.lines;
    m_extra_ = m.extra;
    m_dup_ = m.duplicates;
    m_contra_ = m.contradicting;
    m_order_ = m.out_of_order;
    m_mixed_ = m.mixed;
    m_unparsable_ = m.unparsable_unmatched;
    m_too_long_ = m.too_long;
    m_ignored_ = m.ignored;
    m_read_error_ = m.read_error;
}

std::vector<std::string> Verifier::failure_reasons() const {
    std::vector<std::string> r = program_.failures;
    std::uint64_t records = 0, missing = 0, unparsable = m_unparsable_, misclassified = 0, over_u = 0, over_n = 0,
                  over_e = 0;
    for (const auto& f : fams_) {
        records += f.records;
        missing += f.missing;
        unparsable += f.unparsable;
        misclassified += f.misclassified;
        over_u += f.over_ulps;
        over_n += f.over_norm_ulps;
        over_e += f.over_error;
    }
    if (!m_read_error_.empty()) r.push_back("the answers could not be read to the end: " + m_read_error_);
    if (records == 0) r.push_back("no dataset record with a certified answer was checked");
    if (records > 0 && missing == records && opt_.allow_missing)
        r.push_back("no record has an answer: nothing was checked (--allow-missing accepts some missing answers, not all)");
    if (missing && !opt_.allow_missing)
        r.push_back(plural(missing, "record has", "records have") + " no answer (missing; --allow-missing accepts that)");
    if (m_extra_)
        r.push_back(plural(m_extra_, "answer matches", "answers match") +
                    " no record (extra: an index no record has, out of order, beyond the last record, or mixing indexed "
                    "and positional lines)");
    if (m_dup_)
        r.push_back(plural(m_dup_, "answer repeats", "answers repeat") + " the previous answer's record (duplicated; " +
                    std::to_string(m_contra_) + " contradicting it)");
    if (m_order_)
        r.push_back(plural(m_order_, "answer is", "answers are") +
                    " out of order (an index or \"line\" below the previous answer's)");
    if (m_mixed_)
        r.push_back(plural(m_mixed_, "answer line mixes", "answer lines mix") + " indexed and positional form");
    if (unparsable)
        r.push_back(plural(unparsable, "answer is", "answers are") + " unparsable" +
                    (m_too_long_ ? " (" + plural(m_too_long_, "line", "lines") + " longer than " + std::to_string(line_limit) +
                                       " bytes)"
                                 : std::string()));
    if (misclassified > opt_.max_misclassified)
        r.push_back(plural(misclassified, "answer is", "answers are") + " misclassified (more than --max-misclassified " +
                    std::to_string(opt_.max_misclassified) + ")");
    if (over_u)
        r.push_back(plural(over_u, "answer is", "answers are") + " more than --max-ulps " + std::to_string(opt_.max_ulps) +
                    " ulps off");
    if (over_n)
        r.push_back(plural(over_n, "answer is", "answers are") + " more than --max-norm-ulps " +
                    formats::shortest_decimal(opt_.max_norm_ulps) + " norm ulps off");
    if (over_e)
        r.push_back(plural(over_e, "answer is", "answers are") + " farther than " +
                    (opt_.max_error_in_metres ? "--max-error-m " : "--max-error ") +
                    formats::shortest_decimal(opt_.max_error) + (opt_.max_error_in_metres ? " m" : "") + " from N");
    return r;
}

std::string Verifier::summary_text() const {
    std::uint64_t records = 0, missing = 0, unparsable = m_unparsable_;
    for (const auto& f : fams_) records += f.records, missing += f.missing, unparsable += f.unparsable;
    std::string o = "answers: " + std::to_string(records) + " records, " + std::to_string(records - missing) +
                    " answered, " + std::to_string(missing) + " missing, " + std::to_string(m_extra_) + " extra, " +
                    std::to_string(m_dup_) + " duplicated (" + std::to_string(m_contra_) + " contradicting), " +
                    std::to_string(m_order_) + " out of order, " + std::to_string(unparsable) + " unparsable\n";
    if (dataset_errors_)
        o += "dataset records without a certified answer (skipped): " + std::to_string(dataset_errors_) + "\n";
    if (n_not_compared_)
        o += "dataset records whose certified N is undecided (status checked, N not compared): " +
             std::to_string(n_not_compared_) + "\n";
    if (!program_.text.empty()) o += program_.text + "\n";
    const std::vector<std::string> reasons = failure_reasons();
    o += std::string("result: ") + (reasons.empty() ? "PASS" : "FAIL");
    if (n_not_compared_)
        o += " (N not compared on " + plural(n_not_compared_, "record", "records") +
             " whose certified N is undecided; only their status was checked)";
    o += "\n";
    for (const auto& r : reasons) o += "reason: " + r + "\n";
    return o;
}

std::string Verifier::text_report(const std::string& impl) const {
    std::string o;
    char buf[512];
    std::snprintf(buf, sizeof buf, "verify: implementation %s\n\n", impl.c_str());
    o += buf;
    std::snprintf(buf, sizeof buf, "%-22s %9s %8s %8s %8s %8s %8s %10s %10s\n", "family", "records", "misclass",
                  "missing", "unparse", "median", "p99", "max_ulps", ">limit");
    o += buf;
    std::uint64_t tot[5] = {0, 0, 0, 0, 0};
    for (const auto& f : fams_) {
        bool e1, e2;
        std::uint64_t med = f.ulps.quantile(0.5, e1), p99 = f.ulps.quantile(0.99, e2);
        std::string ms = f.ulps.count ? (e1 ? "" : ">=") + ulps_text(med) : "-";
        std::string ps = f.ulps.count ? (e2 ? "" : ">=") + ulps_text(p99) : "-";
        std::string mx = f.ulps.count ? ulps_text(f.ulps.max) : "-";
        std::snprintf(buf, sizeof buf, "%-22s %9llu %8llu %8llu %8llu %8s %8s %10s %10llu\n", family_name(f.family),
                      static_cast<unsigned long long>(f.records), static_cast<unsigned long long>(f.misclassified),
                      static_cast<unsigned long long>(f.missing), static_cast<unsigned long long>(f.unparsable),
                      ms.c_str(), ps.c_str(), mx.c_str(), static_cast<unsigned long long>(f.over_ulps));
        o += buf;
        tot[0] += f.records, tot[1] += f.misclassified, tot[2] += f.missing, tot[3] += f.unparsable, tot[4] += f.over_ulps;
    }
    std::snprintf(buf, sizeof buf, "%-22s %9llu %8llu %8llu %8llu %8s %8s %10s %10llu\n", "TOTAL",
                  static_cast<unsigned long long>(tot[0]), static_cast<unsigned long long>(tot[1]),
                  static_cast<unsigned long long>(tot[2]), static_cast<unsigned long long>(tot[3]), "", "", "",
                  static_cast<unsigned long long>(tot[4]));
    o += buf;
    o += "\nnormwise error |N_answer - N| / R in units of 2^-53 (norm ulps), and |N_answer - N| in input units\n";
    if (opt_.max_error_in_metres) o += "(max_error: metres, an upper bound rounded up; --max-error-m decided exactly)\n";
    std::snprintf(buf, sizeof buf, "%-22s %9s %9s %9s %11s %8s %11s %8s\n", "family", "reflects", "median", "p99",
                  "max_norm", ">limit", "max_error", ">limit");
    o += buf;
    for (const auto& f : fams_) {
        if (!f.norm.count) continue;
        bool e1, e2;
        std::uint64_t med = f.norm.quantile(0.5, e1), p99 = f.norm.quantile(0.99, e2);
        std::string ms = (e1 ? "" : ">=") + ulps_text(med), ps = (e2 ? "" : ">=") + ulps_text(p99);
        std::snprintf(buf, sizeof buf, "%-22s %9llu %9s %9s %11s %8llu %11s %8llu\n", family_name(f.family),
                      static_cast<unsigned long long>(f.norm.count), ms.c_str(), ps.c_str(),
                      real_text(f.max_norm_ulps).c_str(), static_cast<unsigned long long>(f.over_norm_ulps),
                      real_text(f.max_error).c_str(), static_cast<unsigned long long>(f.over_error));
        o += buf;
    }
    o += "\nconfusion (rows: certified; columns: answer reflects/shadowed/invalid/none/missing/unparsable)\n";
    static const char* rows[3] = {"reflects", "shadowed", "invalid"};
    for (const auto& f : fams_) {
        bool any_off = false;
        for (std::size_t r = 0; r < 3; ++r)
            for (std::size_t c = 0; c < 6; ++c)
                if (f.confusion[r][c] && !correct(static_cast<Status>(r), static_cast<Answer::Kind>(c))) any_off = true;
        if (!any_off) continue;
        o += std::string("  ") + family_name(f.family) + ":\n";
        for (std::size_t r = 0; r < 3; ++r) {
            std::snprintf(buf, sizeof buf, "    %-9s", rows[r]);
            o += buf;
            for (std::size_t c = 0; c < 6; ++c) {
                std::snprintf(buf, sizeof buf, " %9llu", static_cast<unsigned long long>(f.confusion[r][c]));
                o += buf;
            }
            o += "\n";
        }
    }
    o += "(families not listed: every answer classified correctly)\n";
    for (const auto& f : fams_) {
        if (f.worst.empty() && f.misclassified_cases.empty()) continue;
        o += std::string("\nworst cases, ") + family_name(f.family) + ":\n";
        for (const auto& w : f.misclassified_cases)
            o += "  misclassified (certified " + w.certified_status + ", answer " + w.answer_status + "): " + w.record +
                 "\n    answer: " + w.answer + "\n";
        for (const auto& w : f.worst)
            o += "  " + ulps_text(w.ulps) + " ulps, " + real_text(w.norm_ulps) + " norm ulps, error " +
                 real_text(w.error) + ": " + w.record + "\n    answer: " + w.answer + "\n";
    }
    o += "\n" + summary_text();
    return o;
}

namespace {

std::string histogram_json(const UlpHistogram& h) {
    auto u = [](std::uint64_t v) { return std::to_string(v); };
    bool e1, e2;
    std::uint64_t med = h.quantile(0.5, e1), p99 = h.quantile(0.99, e2);
    std::string j = "\"count\":" + u(h.count);
    if (h.count)
        j += ",\"median\":" + u64_json(med) + ",\"median_exact\":" + (e1 ? "true" : "false") + ",\"p99\":" + u64_json(p99) +
             ",\"p99_exact\":" + (e2 ? "true" : "false");
    j += ",\"infinite\":" + u(h.infinite) + ",\"histogram\":[";
    bool first = true;
    for (std::size_t k = 0; k < UlpHistogram::exact_limit; ++k)
        if (h.exact[k]) {
            j += std::string(first ? "" : ",") + "{\"lo\":" + u(k) + ",\"hi\":" + u(k) + ",\"count\":" + u(h.exact[k]) + "}";
            first = false;
        }
    for (std::size_t k = 10; k < 64; ++k)
        if (h.log2[k]) {
            std::uint64_t hi = k == 63 ? UINT64_MAX - 1 : (std::uint64_t{1} << (k + 1)) - 1;
            j += std::string(first ? "" : ",") + "{\"lo\":" + u(std::uint64_t{1} << k) + ",\"hi\":" + u(hi) +
                 ",\"count\":" + u(h.log2[k]) + "}";
            first = false;
        }
    return j + "]";
}

}  // namespace

std::string Verifier::json_report(const std::string& impl) const {
    using formats::json_quote;
    auto u = [](std::uint64_t v) { return std::to_string(v); };
    std::uint64_t records = 0, missing = 0, unparsable = m_unparsable_;
    for (const auto& f : fams_) records += f.records, missing += f.missing, unparsable += f.unparsable;
    const std::vector<std::string> reasons = failure_reasons();
    std::string j = "{\"schema\":2,\"implementation\":" + json_quote(impl);
    j += ",\"thresholds\":{\"max_ulps\":" + u64_json(opt_.max_ulps) + ",\"max_norm_ulps\":" + real_json(opt_.max_norm_ulps) +
         ",\"max_error\":" + real_json(opt_.max_error) + ",\"max_misclassified\":" + u64_json(opt_.max_misclassified) +
         ",\"allow_missing\":" + (opt_.allow_missing ? "true" : "false") + "}";
    j += ",\"pass\":" + std::string(reasons.empty() ? "true" : "false") + ",\"reasons\":[";
    for (std::size_t i = 0; i < reasons.size(); ++i) j += (i ? "," : "") + json_quote(reasons[i]);
    j += "],\"answers\":{\"records\":" + u(records) + ",\"answered\":" + u(records - missing) + ",\"missing\":" + u(missing) +
         ",\"extra\":" + u(m_extra_) + ",\"duplicated\":" + u(m_dup_) + ",\"contradicting\":" + u(m_contra_) +
         ",\"out_of_order\":" + u(m_order_) + ",\"mixed\":" + u(m_mixed_) + ",\"unparsable\":" + u(unparsable) +
         ",\"too_long\":" + u(m_too_long_) + ",\"lines\":" + u(m_lines_) + ",\"ignored\":" + u(m_ignored_) + "}";
    if (!program_.json.empty()) j += ",\"program\":" + program_.json;
    j += ",\"dataset_errors\":" + u(dataset_errors_) + ",\"families\":[";
    static const char* rows[3] = {"reflects", "shadowed", "invalid"};
    for (std::size_t i = 0; i < fams_.size(); ++i) {
        const FamilyReport& f = fams_[i];
        if (i) j += ",";
        j += "{\"name\":" + json_quote(family_name(f.family)) + ",\"records\":" + u(f.records) +
             ",\"misclassified\":" + u(f.misclassified) + ",\"missing\":" + u(f.missing) +
             ",\"unparsable\":" + u(f.unparsable) + ",\"over_max_ulps\":" + u(f.over_ulps) +
             ",\"over_max_norm_ulps\":" + u(f.over_norm_ulps) + ",\"over_max_error\":" + u(f.over_error) +
             ",\"confusion\":{";
        for (std::size_t r = 0; r < 3; ++r) {
            j += std::string(r ? "," : "") + "\"" + rows[r] + "\":{";
            for (std::size_t c = 0; c < 6; ++c)
                j += std::string(c ? "," : "") + "\"" + to_string(static_cast<Answer::Kind>(c)) + "\":" + u(f.confusion[r][c]);
            j += "}";
        }
        j += "},\"ulps\":{" + histogram_json(f.ulps);
        if (f.ulps.count) j += ",\"max\":" + u64_json(f.ulps.max);
        j += "},\"norm_ulps\":{" + histogram_json(f.norm);
        if (f.norm.count) j += ",\"max\":" + real_json(f.max_norm_ulps);
        j += "},\"error\":{\"count\":" + u(f.norm.count);
        if (f.norm.count) j += ",\"max\":" + real_json(f.max_error);
        j += "},\"worst\":[";
        auto cases = [&](const std::vector<WorstCase>& v) {
            for (std::size_t k = 0; k < v.size(); ++k) {
                const WorstCase& w = v[k];
                j += std::string(k ? "," : "") + "{\"ulps\":" + u64_json(w.ulps) + ",\"norm_ulps\":" + real_json(w.norm_ulps) +
                     ",\"error\":" + real_json(w.error) + ",\"certified\":" + json_quote(w.certified_status) +
                     ",\"answer_status\":" + json_quote(w.answer_status) + ",\"answer\":" + w.answer_json +
                     ",\"record\":" + w.record + "}";
            }
        };
        cases(f.worst);
        j += "],\"misclassified_cases\":[";
        cases(f.misclassified_cases);
        j += "]";
        if (f.n_not_compared) j += ",\"n_not_compared\":" + u(f.n_not_compared);  // only then: the bytes of before
        j += "}";
    }
    j += "]";
    if (n_not_compared_) j += ",\"n_not_compared\":" + u(n_not_compared_);
    j += "}\n";
    return j;
}

}  // namespace alhazen::datasets
