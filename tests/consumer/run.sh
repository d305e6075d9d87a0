#!/usr/bin/env bash
# Installs a built alhazen to a temporary prefix and builds and runs two
# consumers against it: tests/consumer/find_package (CMake, find_package
# with CGAL and Boost disabled: the package must not need them) and
# tests/consumer/consumer.cpp compiled with `pkg-config --cflags --libs
# alhazen`.  With --shared it also configures and builds the library with
# -DBUILD_SHARED_LIBS=ON (in the temporary directory), checks that
# libalhazen.so exports only the public API, and runs both consumers on it.
# Usage: tests/consumer/run.sh BUILD_DIR [--shared]     (writes only in a mktemp -d directory)
set -euo pipefail
src="$(cd "$(dirname "$0")/../.." && pwd)"
build="$(cd "${1:?usage: run.sh BUILD_DIR [--shared]}" && pwd)"
shared="${2:-}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cxx="${CXX:-c++}"

consumers() {  # $1 = prefix, $2 = label
    local prefix="$1" label="$2"
    echo "== consumer ($label): find_package(alhazen)"
    cmake --no-warn-unused-cli -S "$src/tests/consumer/find_package" -B "$tmp/fp-$label" -DCMAKE_BUILD_TYPE=Release \
          -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_DISABLE_FIND_PACKAGE_CGAL=ON -DCMAKE_DISABLE_FIND_PACKAGE_Boost=ON >/dev/null
    cmake --build "$tmp/fp-$label" >/dev/null
    "$tmp/fp-$label/consumer"
    echo "== consumer ($label): pkg-config alhazen"
    local flags
    flags="$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs alhazen)"
    echo "pkg-config --cflags --libs alhazen: $flags"
    # shellcheck disable=SC2086
    "$cxx" -std=c++17 -O1 "$src/tests/consumer/consumer.cpp" $flags -Wl,-rpath,"$prefix/lib" -o "$tmp/pc-$label"
    "$tmp/pc-$label"
}

cmake --install "$build" --prefix "$tmp/static" >/dev/null
echo "== installed files (static):"
(cd "$tmp/static" && find . -type f | sort)
if grep -rqiE 'CGAL::|Boost::|alhazen_options|find_dependency\(CGAL' "$tmp/static/lib/cmake/alhazen"; then
    echo "FAIL: the installed CMake package refers to CGAL, Boost or alhazen_options" >&2; exit 1
fi
consumers "$tmp/static" static
# The installed Python package (when the build has it) imports and answers from the prefix alone.
py="$(sed -n 's/^Python_EXECUTABLE:[A-Z]*=//p' "$build/CMakeCache.txt")"
site="$(ls -d "$tmp/static"/lib/python*/site-packages 2>/dev/null | head -1 || true)"
if [[ -n "$site" && -d "$site/alhazen" ]]; then
    echo "== installed Python package: $site/alhazen"
    (cd "$tmp" && PYTHONPATH="$site" "$py" -c "
import alhazen, numpy as np
assert alhazen.__file__.startswith('$site'), alhazen.__file__
r = alhazen.solve((3.0, 0.0, 4.0), (-3.0, 0.0, 4.0))
assert r.status.tolist() == [0] and r.n.tolist() == [[0.0, 0.0, 1.0]] and bool(r.exact[0])
print('python: alhazen', alhazen.version(), 'from the prefix: OK')")
elif grep -q '^ALHAZEN_PYTHON:STRING=ON' "$build/CMakeCache.txt"; then
    echo "FAIL: the build has the Python module but cmake --install did not install it" >&2; exit 1
fi

if [[ "$shared" == "--shared" ]]; then
    launcher=()
    command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
    # The same warning setting as BUILD_DIR's, so the library's compile lines are the same and
    # ccache reuses BUILD_DIR's objects (scripts/run-tests.sh).
    werror="$(sed -n 's/^ALHAZEN_WERROR:BOOL=//p' "$build/CMakeCache.txt")"
    cmake -S "$src" -B "$tmp/shared-build" -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=ON \
          -DALHAZEN_WERROR="${werror:-OFF}" -DALHAZEN_BUILD_TESTS=OFF -DALHAZEN_BUILD_BENCH=OFF -DALHAZEN_PYTHON=OFF \
          "${launcher[@]}" >/dev/null
    cmake --build "$tmp/shared-build" -j2 >/dev/null
    cmake --install "$tmp/shared-build" --prefix "$tmp/shared" >/dev/null
    echo "== installed files (shared):"
    (cd "$tmp/shared" && find . \( -type f -o -type l \) | sort)
    so="$tmp/shared/lib/libalhazen.so"
    [[ -e "$so" ]] || { echo "FAIL: no libalhazen.so" >&2; exit 1; }
    if ls "$tmp/shared/lib"/libalhazen_*.a >/dev/null 2>&1; then echo "FAIL: component archives installed" >&2; exit 1; fi
    nm -D --defined-only "$so" | awk '{print $3}' | c++filt > "$tmp/exports.txt"
    echo "== libalhazen.so exports $(wc -l < "$tmp/exports.txt") symbols"
    if grep -vE '^alhazen::|^ALHAZEN_0$' "$tmp/exports.txt" | grep . ; then
        echo "FAIL: libalhazen.so exports symbols outside the public API (above)" >&2; exit 1
    fi
    if grep -E '^alhazen::(detail|datasets|formats|parallel|cli|core)::' "$tmp/exports.txt"; then
        echo "FAIL: libalhazen.so exports internal symbols (above)" >&2; exit 1
    fi
    grep -q '^alhazen::solve_batch(' "$tmp/exports.txt" || { echo "FAIL: solve_batch not exported" >&2; exit 1; }
    consumers "$tmp/shared" shared
    # grep without -q: under pipefail, grep -q's early exit can kill ldd (SIGPIPE) and fail the check.
    if ! ldd "$tmp/pc-shared" | grep libalhazen.so >/dev/null; then echo "FAIL: the consumer is not linked to libalhazen.so" >&2; exit 1; fi
fi
echo "consumers: PASS"
