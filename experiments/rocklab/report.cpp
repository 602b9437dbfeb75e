#include "experiments/rocklab/report.hpp"

#include <cmath>
#include <cstdio>

namespace stratadem {

std::string curve_csv(const LoadTest& t)
{
    std::string out = "step,axial_strain,platen_strain,lateral_strain,sigma1_Pa,sigma3_Pa,broken_fraction,kinetic_J_"
                      "per_m,elastic_J_per_m\n";
    char line[320];
    for (const LoadRow& r : t.rows) {
        std::snprintf(line, sizeof line, "%ld,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,%.6g,%.6g\n", r.step, r.axial_strain,
                      r.platen_strain, r.lateral_strain, r.sigma1, r.sigma3, r.broken_fraction, r.kinetic, r.elastic);
        out += line;
    }
    return out;
}

nlohmann::json load_test_json(const LoadTest& t, double ke_ratio_bound)
{
    const LoadRow& p = t.rows[t.peak.index];
    return {{"confining_Pa", t.confining},
            {"peak_sigma1_Pa", t.peak.stress},
            {"peak_axial_strain", t.peak.strain},
            {"young_modulus_Pa", t.young},
            {"broken_fraction_at_peak", p.broken_fraction},
            {"broken_fraction_end", t.rows.back().broken_fraction},
            {"ke_ratio_at_peak", t.ke_ratio_at_peak},
            {"ke_ratio_max_before_peak", t.ke_ratio_max},
            {"ke_ratio_bound", ke_ratio_bound},
            {"quasi_static", t.quasi_static},
            {"servo_error_max", t.servo_error_max},
            {"consolidation_steps", t.consolidation_steps},
            {"loading_steps", t.steps},
            {"stop_reason", t.stop_reason},
            {"dt_s", t.dt},
            {"strain_rate_per_s", t.strain_rate},
            {"elements", t.particles},
            {"bonds", t.bonds}};
}

nlohmann::json mohr_coulomb_json(const MohrCoulombFit& f)
{
    return {{"valid", f.valid},
            {"friction_angle_deg", f.phi_deg},
            {"cohesion_Pa", f.c},
            {"intercept_ucs_Pa", f.ucs},
            {"slope_q", f.q},
            {"r2", f.r2},
            {"rms_residual_Pa", f.rms_residual}};
}

nlohmann::json material_json(const MaterialSpec& m)
{
    return {{"name", m.name}, {"density", m.density}, {"kn", m.kn},       {"ks", m.ks},
            {"mu", m.mu},     {"c0", m.c0},           {"eps_b", m.eps_b}, {"bond", bond_rule_name(m.bond)}};
}

}  // namespace stratadem
