// The robust loss of a range fit (docs/fit-case.md, `loss`), one type for the fit's
// options and the residual functor that applies it (issue 12, "one loss type"; the
// functor had its own copy of the enum). The case file spells it none, huber,
// cauchy (jobs::LossKindOf).
#pragma once

namespace aerofit::estimation {

enum class LossKind { kNone, kHuber, kCauchy };

}  // namespace aerofit::estimation
