#pragma once
//! \file statistics.hpp  Descriptive statistics of an ensemble of runs: n, mean, sample standard deviation,
//! min, max, median and the Student-t confidence interval of the mean.
//!
//! Determinism: every sum is taken in the order of the input (the ensemble passes members in seed order),
//! with a two-pass mean / variance, so the same values in the same order give the same bits on every run.
//! Non-finite values (NaN: "undefined", e.g. no monocline yet) are skipped and counted as `missing`.
//!
//! The t quantile is computed, not tabulated: the upper tail of Student's t with ν degrees of freedom is
//! P(T > t) = ½ I_x(ν/2, ½), x = ν / (ν + t²) (I the regularised incomplete beta function, evaluated by
//! its continued fraction, Numerical Recipes §6.4 / DLMF 8.17.22), and the quantile is found by bisection
//! on t to full double precision. ν = 1 (Cauchy, t = tan(π(p − ½))) and ν = 2 (t = (2p − 1)/√(2p(1 − p)))
//! use their closed forms. Exact for every ν (no normal approximation for large ν).
#include <cstddef>
#include <vector>

namespace stratadem {

//! Summary of a sample. Values that are undefined are NaN: everything but n/missing when n = 0;
//! sd and the confidence interval when n < 2.
struct SampleStatistics {
    std::size_t n = 0;        //!< finite values used
    std::size_t missing = 0;  //!< non-finite values skipped
    double mean = 0, sd = 0, min = 0, max = 0, median = 0;
    double ci_low = 0, ci_high = 0;  //!< mean ∓ t_{(1+c)/2, n−1} · sd / √n
    double ci_half_width = 0;
    double confidence = 0.95;
};

//! Statistics of `values` (in this order); `confidence` in (0, 1) for the interval of the mean.
//! sd is the sample standard deviation (divisor n − 1). median: the middle value, or the mean of the
//! two middle values.
SampleStatistics describe_sample(const std::vector<double>& values, double confidence = 0.95);

//! Regularised incomplete beta function I_x(a, b), a, b > 0, x in [0, 1].
double regularized_incomplete_beta(double x, double a, double b);

//! P(T <= t) for Student's t with `dof` > 0 degrees of freedom.
double student_t_cdf(double t, double dof);

//! The p-quantile of Student's t with `dof` > 0 degrees of freedom, p in (0, 1): e.g. (0.975, 4) = 2.7764.
//! Throws std::invalid_argument outside the domain.
double student_t_quantile(double p, double dof);

}  // namespace stratadem
