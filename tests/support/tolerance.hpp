// SPDX-License-Identifier: Apache-2.0
// Comparisons of computed numbers for the tests: CHECK_THAT(got, tol::near(want, rel, abs))
// holds when |got - want| <= rel * max(|got|, |want|) or |got - want| <= abs (Catch2's
// WithinRel || WithinAbs, as one self-contained matcher: Catch2 v2's `||` of matchers keeps
// references to its operands, so it cannot be returned from a function). The defaults are
// those of Catch's Approx (100 float epsilons relative, no absolute margin), so a test states
// a looser or tighter tolerance only where it has a reason to.
#pragma once

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace tol {

inline constexpr double approx_rel = 100.0 * std::numeric_limits<float>::epsilon();

class Near : public Catch::MatcherBase<double> {
 public:
  Near(double want, double rel, double abs) : want_(want), rel_(rel), abs_(abs) {}
  bool match(const double& got) const override {
    const double d = std::abs(got - want_);
    return d <= abs_ || d <= rel_ * std::max(std::abs(got), std::abs(want_));
  }
  std::string describe() const override {
    std::ostringstream s;
    s.precision(17);
    s << "is within " << rel_ << " (relative) or " << abs_ << " (absolute) of " << want_;
    return s.str();
  }

 private:
  double want_, rel_, abs_;
};

inline Near near(double want, double rel = approx_rel, double abs = 0.0) { return {want, rel, abs}; }

}  // namespace tol
