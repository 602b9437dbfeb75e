#pragma once
//! \file tls_line.hpp  The total-least-squares (orthogonal) line of 2D points, from their centred second
//! moments: one owner for the trishear restoration misfit, the trishear figures' straight lines and the
//! interface tangent of the interface-slip measure.
#include <algorithm>
#include <cmath>

namespace stratadem {

struct TlsLine {
    double dir_x = 1.0, dir_y = 0.0;  //!< unit direction of the largest spread, dir_x >= 0
    double residual_ss = 0.0;         //!< sum of squared distances of the points to the line (m^2 for m)
};

//! From sxx = sum (x - mean x)^2, syy = sum (y - mean y)^2 and sxy = sum (x - mean x)(y - mean y): the line
//! through the mean along the scatter matrix's larger eigenvector; its residual is the smaller eigenvalue.
//! All moments 0 (coincident points) give the x direction.
inline TlsLine tls_line(double sxx, double syy, double sxy)
{
    TlsLine l;
    const double half = 0.5 * (sxx - syy);
    l.residual_ss = std::max(0.0, 0.5 * (sxx + syy) - std::sqrt(half * half + sxy * sxy));
    const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);
    l.dir_x = std::cos(angle);
    l.dir_y = std::sin(angle);
    if (l.dir_x < 0) l.dir_x = -l.dir_x, l.dir_y = -l.dir_y;
    return l;
}

}  // namespace stratadem
