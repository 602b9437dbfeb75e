//! \file bench_models.cpp  The bench's models and cases (bench_models.hpp).
#include "bench/bench_models.hpp"

#include <stdexcept>
#include <vector>

namespace stratadem::bench {

const char* model_name(Model m)
{
    switch (m) {
    case Model::repulsion:
        return "repulsion";
    case Model::bonded:
        return "bonded";
    case Model::frictional:
        return "frictional";
    }
    return "?";
}

PairRule rule_of(Model m)
{
    const PackRecipe rc;
    PairRule r;
    r.kn = rc.kn;
    if (m == Model::bonded) {
        r.bond = 1;
        r.eps_b = 0.01;
    } else if (m == Model::frictional) {
        r.ks = 0.5 * rc.kn;
        r.mu = 0.6;
        r.c0 = 0.0;
    }
    return r;
}

std::unique_ptr<Engine> make_engine(Model m, const SettledPack& pack)
{
    const PackRecipe rc;
    auto e =
        std::make_unique<Engine>(bench_params(kDamping), pack_particles(pack, rc), std::vector<PairRule>{rule_of(m)}, 1,
                                 box_walls(pack, rc.kn), std::vector<Body>{});
    if (m == Model::bonded) e->create_bonds(kBondTolerance);
    e->set_time_step(rc.dt_factor * e->critical_step(6).dt);  // after bonding: bonds count in Z
    return e;
}

Case parse_case(const std::string& text)
{
    const auto slash = text.find('/');
    const std::string usage = "bench case '" + text +
                              "': expected <model>/<N>, e.g. frictional/50000 "
                              "(models repulsion, bonded, frictional)";
    if (slash == std::string::npos) throw std::invalid_argument(usage);
    Case c;
    const std::string model = text.substr(0, slash);
    bool known = false;
    for (Model m : {Model::repulsion, Model::bonded, Model::frictional})
        if (model == model_name(m)) {
            c.model = m;
            known = true;
        }
    std::size_t used = 0;
    try {
        c.n = std::stoi(text.substr(slash + 1), &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (!known || used == 0 || used != text.size() - slash - 1 || c.n <= 0) throw std::invalid_argument(usage);
    return c;
}

bool case_selected(const std::string& name, const std::string& filter)
{
    if (filter.empty() || filter.back() != '$') return name.find(filter) != std::string::npos;
    const std::string tail = filter.substr(0, filter.size() - 1);
    return name.size() >= tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace stratadem::bench
