#include "ades/harness/clopper_pearson.hpp"

namespace ades::harness {
namespace {

// The continued fraction of I_x(a, b) (modified Lentz), which converges fast for
// x < (a + 1) / (a + b + 2).
double betaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300, kEps = 1e-16;
  constexpr int kMaxIterations = 100000;  // enough for a, b up to ~1e9
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0, d = 1.0 - qab * x / qap;
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= kMaxIterations; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));  // even step
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));  // odd step
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < kEps) break;
  }
  return h;
}

}  // namespace

double regularizedIncompleteBeta(double a, double b, double x) {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0) || !(x <= 1.0)) return NAN;
  if (x == 0.0) return 0.0;
  if (x == 1.0) return 1.0;
  // x^a (1 - x)^b / (a B(a, b)), in logarithms so that large a, b do not overflow.
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(log_front);
  if (x < (a + 1.0) / (a + b + 2.0)) return front * betaContinuedFraction(a, b, x) / a;
  return 1.0 - front * betaContinuedFraction(b, a, 1.0 - x) / b;  // I_x(a,b) = 1 - I_{1-x}(b,a)
}

double betaQuantile(double p, double a, double b) {
  if (!(p >= 0.0) || !(p <= 1.0) || !(a > 0.0) || !(b > 0.0)) return NAN;
  if (p == 0.0) return 0.0;
  if (p == 1.0) return 1.0;
  double lo = 0.0, hi = 1.0;  // I_x(a, b) increases with x
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (regularizedIncompleteBeta(a, b, mid) < p)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

ProportionInterval clopperPearson(long k, long n, double level) {
  ProportionInterval out;
  if (n <= 0 || k < 0 || k > n || !(level > 0.0) || !(level < 1.0)) return out;
  const double alpha = 1.0 - level;
  const double kd = double(k), nd = double(n);
  out.low = k == 0 ? 0.0 : betaQuantile(alpha / 2.0, kd, nd - kd + 1.0);
  out.high = k == n ? 1.0 : betaQuantile(1.0 - alpha / 2.0, kd + 1.0, nd - kd);
  return out;
}

}  // namespace ades::harness
