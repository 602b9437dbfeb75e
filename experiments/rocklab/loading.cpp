#include "experiments/rocklab/loading.hpp"

#include "experiments/rocklab/gauge.hpp"
#include "experiments/rocklab/walls.hpp"
#include "kernels/diagnostics.hpp"
#include "kernels/energy.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stratadem {
LoadTest run_load_test(LabSample& sample, const LabSpec& lab, double confining,
                       const std::function<void(double, double)>& progress)
{
    Engine& e = *sample.scene.engine;
    const MaterialSpec& m = sample.scene.spec.materials[sample.material];
    const double dt = sample.scene.dt;
    const bool confined = confining > 0;
    LabWalls walls(sample, lab);
    LoadTest t;
    t.confining = confining;
    t.dt = dt;
    t.strain_rate = lab.strain_per_step / dt;
    t.particles = e.state().n;
    t.bonds = sample.bonds;
    // walls are updated every step when servo-controlled, else once a record interval
    const long record = std::max(1L, lab.record_every);
    const long chunk = confined ? 1 : record;

    // ---- consolidation: all four walls servo-controlled to sigma_3 (within 1%)
    if (confined) t.consolidation_steps = consolidate(sample, lab, confining, 0.01 * confining);
    e.set_bodies_moving(true);

    // ---- axial loading: the platens close at strain_per_step * h0 per step (ramped), sides free or servoed
    // the free-sided sample's width is that of the cut block (its lateral walls stand far off)
    const double h0 = walls.height(), w0 = confined ? walls.span() : sample.width_for_stress;
    const GaugeParticles gauge(e.state(), 0.25);  // the sample's own strain, free of the platen contacts
    const double gauge0 = gauge.length(e.state());
    const double v_full = 0.5 * lab.strain_per_step * h0 / dt;  // each platen
    const long ramp = std::max(1L, lab.ramp_steps);
    double peak = -1e300, peak_strain = 0;
    double low_since = -1.0;  // strain at which the stress last fell below stop_fraction, or -1
    const int bonds = std::max(1, sample.bonds);
    for (long step = 0;; step += chunk) {
        const double ramp_factor = std::min(1.0, double(step + chunk / 2) / ramp);
        walls.move_out(bottom_platen, -v_full * ramp_factor);
        walls.move_out(top_platen, -v_full * ramp_factor);
        double s_left = 0, s_right = 0;
        if (confined) {
            s_left = walls.servo(left_wall, confining);
            s_right = walls.servo(right_wall, confining);
        }
        if (step % record == 0) {
            LoadRow r;
            r.step = step;
            r.axial_strain = (gauge0 - gauge.length(e.state())) / gauge0;
            r.platen_strain = (h0 - walls.height()) / h0;
            r.lateral_strain = confined ? (walls.span() - w0) / w0 : 0.0;
            const double face = confined ? walls.span() : w0;
            r.sigma1 = 0.5 * (walls.stress(bottom_platen, face) + walls.stress(top_platen, face));
            r.sigma3 = 0.5 * (s_left + s_right);
            r.broken_fraction = double(count_broken(e.bonds())) / bonds;
            r.kinetic = kinetic_energy(e.state());
            r.elastic = pair_elastic_energy(e.state(), e.neighbours(), e.pair_forces(), m.kn, m.ks);
            t.rows.push_back(r);
            if (r.sigma1 > peak) {
                peak = r.sigma1;
                peak_strain = r.axial_strain;
            }
            if (progress && t.rows.size() % 50 == 1) progress(r.axial_strain, r.sigma1);
            const double rise = peak - confining;
            // a drop below stop_fraction counts 0.1% of strain past the peak (not noise); under
            // confinement only once it has lasted 0.5% of strain (stick-slip drops recover)
            const bool low =
                rise > 0 && r.sigma1 - confining < lab.stop_fraction * rise && r.axial_strain > peak_strain + 1e-3;
            if (!low)
                low_since = -1.0;
            else if (low_since < 0)
                low_since = r.axial_strain;
            if (r.axial_strain >= lab.max_strain) {
                t.stop_reason = "axial strain reached lab.max_strain";
            } else if (low && (!confined || r.axial_strain >= low_since + 0.005)) {
                t.stop_reason = confined ? "stress stayed below lab.stop_fraction of the peak for 0.5% of strain"
                                         : "stress fell below lab.stop_fraction of the peak";
            } else if (peak_strain > 0 && r.axial_strain > 2 * peak_strain + 0.005) {
                t.stop_reason = "no new peak by twice the peak strain + 0.5% (residual plateau)";
            }
            if (!t.stop_reason.empty()) {
                t.steps = step;
                break;
            }
        }
        e.run(chunk);
    }

    // ---- what the curve says
    std::vector<double> strain, sigma1;
    for (const LoadRow& r : t.rows) {
        strain.push_back(r.axial_strain);
        sigma1.push_back(r.sigma1);
    }
    t.peak = peak_of(strain, sigma1);
    t.young = secant_modulus(strain, sigma1, confining);
    const LoadRow& at_peak = t.rows[t.peak.index];
    t.ke_ratio_at_peak = at_peak.elastic > 0 ? at_peak.kinetic / at_peak.elastic : 0.0;
    // quasi-static: the loading up to failure (after the ramp, from 10% of the peak's rise to the row
    // before the peak) kept KE/elastic below the bound; the burst of failure itself is reported apart
    for (std::size_t i = 0; i <= t.peak.index; ++i) {
        const LoadRow& r = t.rows[i];
        if (r.step < ramp) continue;
        const bool loading = i < t.peak.index && r.sigma1 - confining >= 0.1 * (t.peak.stress - confining);
        if (loading && r.elastic > 0) t.ke_ratio_max = std::max(t.ke_ratio_max, r.kinetic / r.elastic);
        if (confined) t.servo_error_max = std::max(t.servo_error_max, std::abs(r.sigma3 - confining) / confining);
    }
    t.quasi_static = t.ke_ratio_max < lab.ke_ratio_max;
    return t;
}

}  // namespace stratadem
