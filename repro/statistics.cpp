//! \file statistics.cpp  Sample statistics and Student's t quantiles (see statistics.hpp).
#include "repro/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace stratadem {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

//! Continued fraction of I_x(a, b) (modified Lentz; Numerical Recipes betacf), converging fast for
//! x < (a + 1) / (a + b + 2).
double beta_continued_fraction(double x, double a, double b)
{
    constexpr double tiny = 1e-300, eps = 1e-16;
    const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
    double c = 1.0, d = 1.0 - qab * x / qap;
    if (std::abs(d) < tiny) d = tiny;
    d = 1.0 / d;
    double h = d;
    for (int m = 1; m <= 10000; ++m) {
        const double m2 = 2.0 * m;
        double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        if (std::abs(d) < tiny) d = tiny;
        c = 1.0 + aa / c;
        if (std::abs(c) < tiny) c = tiny;
        d = 1.0 / d;
        h *= d * c;
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        if (std::abs(d) < tiny) d = tiny;
        c = 1.0 + aa / c;
        if (std::abs(c) < tiny) c = tiny;
        d = 1.0 / d;
        const double del = d * c;
        h *= del;
        if (std::abs(del - 1.0) < eps) break;
    }
    return h;
}

//! I_x(a, b) given both x and y = 1 - x (so that neither loses digits to a subtraction).
double ibeta(double x, double y, double a, double b)
{
    if (x <= 0.0) return 0.0;
    if (y <= 0.0) return 1.0;
    const double ln_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log(y);
    const double front = std::exp(ln_front);
    if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_continued_fraction(x, a, b) / a;
    return 1.0 - front * beta_continued_fraction(y, b, a) / b;
}

//! P(T > t) for t >= 0: ½ I_x(ν/2, ½), x = ν / (ν + t²), 1 - x = t² / (ν + t²).
double upper_tail(double t, double dof)
{
    const double t2 = t * t;
    return 0.5 * ibeta(dof / (dof + t2), t2 / (dof + t2), 0.5 * dof, 0.5);
}

//! The t >= 0 with P(T > t) = q, q in (0, ½].
double upper_quantile(double q, double dof)
{
    if (q >= 0.5) return 0.0;
    if (dof == 1.0) return 1.0 / std::tan(kPi * q);  // Cauchy
    if (dof == 2.0) return (1.0 - 2.0 * q) / std::sqrt(2.0 * q * (1.0 - q));
    double lo = 0.0, hi = 1.0;
    while (upper_tail(hi, dof) > q) {
        lo = hi;
        hi *= 2.0;
        if (!std::isfinite(hi)) return std::numeric_limits<double>::infinity();
    }
    for (int it = 0; it < 2000; ++it) {  // bisection to the last bit (about 60 halvings)
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        (upper_tail(mid, dof) > q ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

}  // namespace

double regularized_incomplete_beta(double x, double a, double b)
{
    if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0 && x <= 1.0))
        throw std::invalid_argument("regularized_incomplete_beta: need a, b > 0 and x in [0, 1]");
    return ibeta(x, 1.0 - x, a, b);
}

double student_t_cdf(double t, double dof)
{
    if (!(dof > 0.0)) throw std::invalid_argument("student_t_cdf: degrees of freedom must be > 0");
    if (std::isnan(t)) return kNaN;
    const double tail = upper_tail(std::abs(t), dof);
    return t >= 0 ? 1.0 - tail : tail;
}

double student_t_quantile(double p, double dof)
{
    if (!(dof > 0.0)) throw std::invalid_argument("student_t_quantile: degrees of freedom must be > 0");
    if (!(p > 0.0 && p < 1.0))
        throw std::invalid_argument("student_t_quantile: p must be in (0, 1), got " + std::to_string(p));
    if (p == 0.5) return 0.0;
    // the tail below ½ is exact: 1 - p has no rounding error for p in [½, 1) (Sterbenz)
    return p > 0.5 ? upper_quantile(1.0 - p, dof) : -upper_quantile(p, dof);
}

SampleStatistics describe_sample(const std::vector<double>& values, double confidence)
{
    if (!(confidence > 0.0 && confidence < 1.0))
        throw std::invalid_argument("describe_sample: confidence must be in (0, 1)");
    SampleStatistics s;
    s.confidence = confidence;
    std::vector<double> v;
    v.reserve(values.size());
    for (const double x : values) {
        if (std::isfinite(x))
            v.push_back(x);
        else
            ++s.missing;
    }
    s.n = v.size();
    s.mean = s.sd = s.min = s.max = s.median = s.ci_low = s.ci_high = s.ci_half_width = kNaN;
    if (s.n == 0) return s;
    double sum = 0.0;
    s.min = s.max = v[0];
    for (const double x : v) {  // input order
        sum += x;
        s.min = std::min(s.min, x);
        s.max = std::max(s.max, x);
    }
    s.mean = sum / static_cast<double>(s.n);
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    const std::size_t mid = s.n / 2;
    s.median = s.n % 2 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
    if (s.n < 2) return s;
    double ss = 0.0;
    for (const double x : v) ss += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(ss / static_cast<double>(s.n - 1));
    const double t = upper_quantile(0.5 * (1.0 - confidence), static_cast<double>(s.n - 1));
    s.ci_half_width = t * s.sd / std::sqrt(static_cast<double>(s.n));
    s.ci_low = s.mean - s.ci_half_width;
    s.ci_high = s.mean + s.ci_half_width;
    return s;
}

}  // namespace stratadem
