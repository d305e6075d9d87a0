// alhazen paths — Pack<D, U>: U Highway vectors used as one wider vector by
// the SIMD batch kernel (simd_kernel-inl.h; docs/paths.md, "SIMD batch path").
//
// Why: the kernel is a long chain of dependent operations (divisions and
// square roots among them), so one vector at a time is bound by latency;
// U independent vectors in the same basic blocks let the CPU overlap them.
// Every operation applies the same Highway operation to each of the U
// vectors, lane by lane, so a lane's arithmetic is exactly that of one vector
// (the bit-identity argument is unchanged); a loop over the pack runs until
// no lane of any vector is active.
#if defined(ALHAZEN_SIMD_PACK_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef ALHAZEN_SIMD_PACK_INL_H_
#undef ALHAZEN_SIMD_PACK_INL_H_
#else
#define ALHAZEN_SIMD_PACK_INL_H_
#endif

#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace alhazen::paths::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

template <class D, int U>
struct Pack {
    hn::Vec<D> v[U];
};
template <class D, int U>
struct PackMask {
    hn::Mask<D> m[U];
};

#define ALHAZEN_PACK_MAP(EXPR)        \
    Pack<D, U> r;                     \
    for (int j = 0; j < U; ++j) r.v[j] = EXPR; \
    return r
#define ALHAZEN_PACK_MAPM(EXPR)           \
    PackMask<D, U> r;                     \
    for (int j = 0; j < U; ++j) r.m[j] = EXPR; \
    return r
#define ALHAZEN_PACK_BINOP(op)                                                           \
    template <class D, int U>                                                            \
    HWY_INLINE Pack<D, U> operator op(const Pack<D, U>& a, const Pack<D, U>& b) {       \
        ALHAZEN_PACK_MAP(a.v[j] op b.v[j]);                                              \
    }
#define ALHAZEN_PACK_CMP(op)                                                             \
    template <class D, int U>                                                            \
    HWY_INLINE PackMask<D, U> operator op(const Pack<D, U>& a, const Pack<D, U>& b) {   \
        ALHAZEN_PACK_MAPM(a.v[j] op b.v[j]);                                             \
    }
ALHAZEN_PACK_BINOP(+)
ALHAZEN_PACK_BINOP(-)
ALHAZEN_PACK_BINOP(*)
ALHAZEN_PACK_BINOP(/)
ALHAZEN_PACK_CMP(<)
ALHAZEN_PACK_CMP(>)
ALHAZEN_PACK_CMP(<=)
ALHAZEN_PACK_CMP(>=)
ALHAZEN_PACK_CMP(==)
#undef ALHAZEN_PACK_BINOP
#undef ALHAZEN_PACK_CMP

template <class D, int U>
HWY_INLINE Pack<D, U> Abs(const Pack<D, U>& a) { ALHAZEN_PACK_MAP(hn::Abs(a.v[j])); }
template <class D, int U>
HWY_INLINE Pack<D, U> Neg(const Pack<D, U>& a) { ALHAZEN_PACK_MAP(hn::Neg(a.v[j])); }
template <class D, int U>
HWY_INLINE Pack<D, U> Sqrt(const Pack<D, U>& a) { ALHAZEN_PACK_MAP(hn::Sqrt(a.v[j])); }
template <class D, int U>
HWY_INLINE Pack<D, U> Max(const Pack<D, U>& a, const Pack<D, U>& b) { ALHAZEN_PACK_MAP(hn::Max(a.v[j], b.v[j])); }
template <class D, int U>
HWY_INLINE Pack<D, U> MulAdd(const Pack<D, U>& a, const Pack<D, U>& b, const Pack<D, U>& c) {
    ALHAZEN_PACK_MAP(hn::MulAdd(a.v[j], b.v[j], c.v[j]));
}
template <class D, int U>
HWY_INLINE Pack<D, U> Select(const PackMask<D, U>& m, const Pack<D, U>& a, const Pack<D, U>& b) {
    ALHAZEN_PACK_MAP(hn::IfThenElse(m.m[j], a.v[j], b.v[j]));
}
template <class D, int U>
HWY_INLINE Pack<D, U> SelectZero(const PackMask<D, U>& m, const Pack<D, U>& a) {
    ALHAZEN_PACK_MAP(hn::IfThenElseZero(m.m[j], a.v[j]));
}
template <class D, int U>
HWY_INLINE PackMask<D, U> And(const PackMask<D, U>& a, const PackMask<D, U>& b) {
    ALHAZEN_PACK_MAPM(hn::And(a.m[j], b.m[j]));
}
template <class D, int U>
HWY_INLINE PackMask<D, U> Or(const PackMask<D, U>& a, const PackMask<D, U>& b) {
    ALHAZEN_PACK_MAPM(hn::Or(a.m[j], b.m[j]));
}
/// !a & b (Highway's AndNot).
template <class D, int U>
HWY_INLINE PackMask<D, U> AndNot(const PackMask<D, U>& a, const PackMask<D, U>& b) {
    ALHAZEN_PACK_MAPM(hn::AndNot(a.m[j], b.m[j]));
}
template <class D, int U>
HWY_INLINE PackMask<D, U> Not(const PackMask<D, U>& a) { ALHAZEN_PACK_MAPM(hn::Not(a.m[j])); }
/// True when no lane of any vector is set.
template <class D, int U>
HWY_INLINE bool None(const PackMask<D, U>& a) {
    bool none = true;
    for (int j = 0; j < U; ++j) none = none && hn::AllFalse(D(), a.m[j]);
    return none;
}
#undef ALHAZEN_PACK_MAP
#undef ALHAZEN_PACK_MAPM

}  // namespace alhazen::paths::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // include guard (per target)
