// A program using the installed alhazen library (tests/consumer/run.sh builds
// it with find_package and with pkg-config).  Exits 0 when the answers equal
// hand-derived values: S = (3,0,4) and L = (-3,0,4) mirror each other about
// the z axis, so N is the pole (0,0,1) exactly; S = (0,0,-3), L = (0,0,3) is
// antiparallel, hence shadowed; radius -1 is invalid.
#include <alhazen/alhazen.hpp>

#include <cstdio>
#include <cstring>
#include <vector>

int main() {
    alhazen::DoubleQuery a;
    a.s = {3.0, 0.0, 4.0};
    a.l = {-3.0, 0.0, 4.0};
    alhazen::DoubleQuery b;
    b.s = {0.0, 0.0, -3.0};
    b.l = {0.0, 0.0, 3.0};
    alhazen::DoubleQuery c = a;
    c.radius = -1.0;
    std::vector<alhazen::Query> qs = {alhazen::to_query(a), alhazen::to_query(b), alhazen::to_query(c)};
    std::vector<alhazen::Result> r = alhazen::solve_batch(qs, alhazen::Path::certified, {}, 2);
    alhazen::NumberParse p = alhazen::parse_number("1/3");
    const bool ok = r.size() == 3 && r[0].classification.status == alhazen::Status::reflects && r[0].n[0] == 0.0 &&
                    r[0].n[1] == 0.0 && r[0].n[2] == 1.0 && r[0].n_exact &&
                    r[1].classification.status == alhazen::Status::shadowed &&
                    r[2].classification.status == alhazen::Status::invalid &&
                    r[2].classification.flags.has(alhazen::Flag::bad_radius) && p.ok && !p.value.is_double() &&
                    p.value.exact_text() == "1/3";
    std::printf("alhazen %s: %s N = (%g, %g, %g) exact=%d; %s; %s; 1/3 -> %s\n", alhazen::version(),
                alhazen::to_string(r[0].classification.status), r[0].n[0], r[0].n[1], r[0].n[2], int(r[0].n_exact),
                alhazen::to_string(r[1].classification.status), alhazen::to_string(r[2].classification.status),
                p.value.exact_text().c_str());
    std::puts(ok ? "consumer: OK" : "consumer: WRONG ANSWERS");
    return ok ? 0 : 1;
}
