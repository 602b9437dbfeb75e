#include "experiments/rocklab/tests.hpp"

#include <cstdio>

namespace stratadem {
namespace {

LoadTest one_test(const SceneSpec& spec, double confining, const LabProgress& progress)
{
    LabSample sample = make_lab_sample(spec, confining > 0);
    char head[160];
    std::snprintf(head, sizeof head, "seed %llu, sigma3 %.3g MPa: %d elements, %d bonds, dt %.3g s",
                  static_cast<unsigned long long>(spec.seed), confining * 1e-6, sample.scene.engine->state().n,
                  sample.bonds, sample.scene.dt);
    if (progress) progress(head);
    return run_load_test(sample, spec.lab, confining, [&](double strain, double sigma1) {
        if (!progress) return;
        char line[160];
        std::snprintf(line, sizeof line, "  seed %llu, sigma3 %.3g MPa: strain %.4f, sigma1 %.4g MPa",
                      static_cast<unsigned long long>(spec.seed), confining * 1e-6, strain, sigma1 * 1e-6);
        progress(line);
    });
}

}  // namespace

LoadTest lab_ucs(const SceneSpec& spec, const LabProgress& progress)
{
    return one_test(spec, 0.0, progress);
}

BiaxialSeries lab_biaxial(const SceneSpec& spec, const LabProgress& progress)
{
    BiaxialSeries out;
    std::vector<double> s3, s1;
    for (double c : spec.lab.confining) {
        out.tests.push_back(one_test(spec, c, progress));
        s3.push_back(c);
        s1.push_back(out.tests.back().peak.stress);
    }
    out.fit = fit_mohr_coulomb(s3, s1);
    return out;
}

BulkProperties measure_bulk(const SceneSpec& spec, bool need_ucs_test, bool need_biaxial, const LabProgress& progress)
{
    BulkProperties b;
    auto take_ucs = [&](const LoadTest& t) {
        b.has_ucs_test = true;
        b.young = t.young;
        b.ucs = t.peak.stress;
    };
    if (need_biaxial) {
        const BiaxialSeries s = lab_biaxial(spec, progress);
        b.has_biaxial = true;
        b.phi_deg = s.fit.phi_deg;
        b.cohesion = s.fit.c;
        b.fit_r2 = s.fit.r2;
        for (const LoadTest& t : s.tests) {
            b.quasi_static = b.quasi_static && t.quasi_static;
            if (t.confining == 0 && need_ucs_test) take_ucs(t);  // the same sample and test: not run twice
        }
    }
    if (need_ucs_test && !b.has_ucs_test) {
        const LoadTest t = lab_ucs(spec, progress);
        take_ucs(t);
        b.quasi_static = b.quasi_static && t.quasi_static;
    }
    return b;
}

}  // namespace stratadem
