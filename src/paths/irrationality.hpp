// alhazen paths — exact proof that r has no rational root (irrationality.cpp;
// docs/paths.md, "Irrationality certificate").
#pragma once

#include "alhazen/types.hpp"

namespace alhazen::paths {

/// Returns true only if the quartic r(y) of q (docs/derivation.md §3) certainly has no
/// rational root: some odd prime p with p not dividing the leading
/// coefficient leaves r without a root modulo p.  false means "not proved"
/// (r may or may not have a rational root).  Requires non-parallel q.
bool quartic_has_no_rational_root(const DoubleQuery& q) noexcept;

}  // namespace alhazen::paths
