#pragma once
/// Exact binomial intervals: the Clopper–Pearson interval of k successes in n trials from the
/// quantiles of the beta distribution, with the regularized incomplete beta function computed
/// by its continued fraction and inverted by bisection. No library beyond <cmath>.
#include <cmath>

namespace ades::harness {

/// I_x(a, b), the regularized incomplete beta function (the CDF of Beta(a, b) at x), for
/// a, b > 0 and x in [0, 1]; accurate to about 1e-14. NaN outside that domain.
double regularizedIncompleteBeta(double a, double b, double x);

/// The p-quantile of Beta(a, b): the x in [0, 1] with I_x(a, b) = p, by bisection to 1e-15.
/// NaN for p outside [0, 1] or a, b <= 0.
double betaQuantile(double p, double a, double b);

/// A two-sided interval for a proportion, each end a share in [0, 1].
struct ProportionInterval {
  double low = NAN;   ///< share, lower end
  double high = NAN;  ///< share, upper end
};

/// The Clopper–Pearson ("exact") interval for k successes in n trials at confidence `level`:
/// low = Beta quantile (1 - level) / 2 of (k, n - k + 1), 0 when k = 0; high = Beta quantile
/// (1 + level) / 2 of (k + 1, n - k), 1 when k = n. NaN ends when n <= 0 or k is not in [0, n].
ProportionInterval clopperPearson(long k, long n, double level = 0.95);

}  // namespace ades::harness
