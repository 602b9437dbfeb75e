#include "core/lab/lab_fit.hpp"

#include <cmath>

namespace stratadem {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

Peak peak_of(const std::vector<double>& strain, const std::vector<double>& stress)
{
    Peak p;
    p.stress = -1e300;
    for (std::size_t i = 0; i < stress.size(); ++i)
        if (stress[i] > p.stress) {
            p.stress = stress[i];
            p.strain = strain[i];
            p.index = i;
        }
    if (stress.empty()) p.stress = 0;
    return p;
}

double secant_modulus(const std::vector<double>& strain, const std::vector<double>& stress, double stress0, double lo,
                      double hi)
{
    const Peak p = peak_of(strain, stress);
    const double rise = p.stress - stress0;
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i <= p.index && i < stress.size(); ++i) {
        const double f = (stress[i] - stress0) / rise;
        if (!(f >= lo && f <= hi)) continue;
        n += 1;
        sx += strain[i];
        sy += stress[i];
        sxx += strain[i] * strain[i];
        sxy += strain[i] * stress[i];
    }
    const double den = n * sxx - sx * sx;
    if (n < 3 || !(rise > 0) || den <= 0) return 0.0;
    return (n * sxy - sx * sy) / den;
}

MohrCoulombFit fit_mohr_coulomb(const std::vector<double>& sigma3, const std::vector<double>& sigma1_peak)
{
    MohrCoulombFit fit;
    const std::size_t n = std::min(sigma3.size(), sigma1_peak.size());
    double sx = 0, sy = 0;
    for (std::size_t i = 0; i < n; ++i) {
        sx += sigma3[i];
        sy += sigma1_peak[i];
    }
    if (n < 2) return fit;
    const double mx = sx / n, my = sy / n;
    double sxx = 0, sxy = 0, syy = 0;
    for (std::size_t i = 0; i < n; ++i) {
        sxx += (sigma3[i] - mx) * (sigma3[i] - mx);
        sxy += (sigma3[i] - mx) * (sigma1_peak[i] - my);
        syy += (sigma1_peak[i] - my) * (sigma1_peak[i] - my);
    }
    if (sxx <= 0) return fit;
    fit.q = sxy / sxx;
    fit.ucs = my - fit.q * mx;
    double ss_res = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double e = sigma1_peak[i] - (fit.ucs + fit.q * sigma3[i]);
        ss_res += e * e;
    }
    fit.r2 = syy > 0 ? 1.0 - ss_res / syy : 1.0;
    fit.rms_residual = std::sqrt(ss_res / n);
    if (fit.q <= 1) return fit;
    fit.phi_deg = std::asin((fit.q - 1) / (fit.q + 1)) * 180.0 / kPi;
    fit.c = fit.ucs / (2 * std::sqrt(fit.q));
    fit.valid = true;
    return fit;
}

double mohr_coulomb_peak(double phi_deg, double c, double sigma3)
{
    const double s = std::sin(phi_deg * kPi / 180.0);
    const double q = (1 + s) / (1 - s);
    return 2 * c * std::sqrt(q) + q * sigma3;
}

}  // namespace stratadem
