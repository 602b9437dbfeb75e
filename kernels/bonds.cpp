#include "kernels/bonds.hpp"

#include <algorithm>
#include <tuple>

namespace stratadem {

void set_bonds(const std::vector<std::int64_t>& a, const std::vector<std::int64_t>& b, const std::vector<int>& broken,
               std::int64_t id_limit, Bonds& bonds)
{
    std::vector<std::tuple<std::int64_t, std::int64_t, int>> all;
    all.reserve(a.size());
    for (std::size_t k = 0; k < a.size(); ++k)
        all.emplace_back(std::min(a[k], b[k]), std::max(a[k], b[k]), broken.empty() ? 0 : broken[k]);
    std::sort(all.begin(), all.end());
    // keep one entry per pair; a broken flag wins (breaking is irreversible)
    std::vector<std::tuple<std::int64_t, std::int64_t, int>> unique;
    for (const auto& t : all) {
        if (!unique.empty() && std::get<0>(unique.back()) == std::get<0>(t) &&
            std::get<1>(unique.back()) == std::get<1>(t))
            std::get<2>(unique.back()) |= std::get<2>(t);
        else
            unique.push_back(t);
    }
    const int nb = static_cast<int>(unique.size());
    bonds.count = nb;
    bonds.a = View1<std::int64_t>("dem::bond::a", nb);
    bonds.b = View1<std::int64_t>("dem::bond::b", nb);
    bonds.broken = View1<int>("dem::bond::broken", nb);
    bonds.offset = View1<int>("dem::bond::offset", id_limit + 2);
    auto ha = Kokkos::create_mirror_view(bonds.a);
    auto hb = Kokkos::create_mirror_view(bonds.b);
    auto hbr = Kokkos::create_mirror_view(bonds.broken);
    auto hoff = Kokkos::create_mirror_view(bonds.offset);
    std::int64_t next = 0;
    for (int k = 0; k < nb; ++k) {
        ha(k) = std::get<0>(unique[k]);
        hb(k) = std::get<1>(unique[k]);
        hbr(k) = std::get<2>(unique[k]);
        while (next <= ha(k)) hoff(next++) = k;
    }
    while (next < id_limit + 2) hoff(next++) = nb;
    Kokkos::deep_copy(bonds.a, ha);
    Kokkos::deep_copy(bonds.b, hb);
    Kokkos::deep_copy(bonds.broken, hbr);
    Kokkos::deep_copy(bonds.offset, hoff);
}

int create_bonds(const State& s, const NeighbourList& nl, const View1<PairRule>& rules, int nmat, double tolerance,
                 Bonds& bonds, std::int64_t min_id)
{
    auto h = to_host(s);
    auto pi = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.pair_i);
    auto pj = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.pair_j);
    auto hr = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rules);
    std::vector<std::int64_t> a, b;
    std::vector<int> br;
    std::int64_t id_limit = 0;
    for (int i = 0; i < h.n; ++i) id_limit = std::max(id_limit, h.id(i) + 1);
    if (bonds.count > 0) {
        auto oa = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bonds.a);
        auto ob = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bonds.b);
        auto obr = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bonds.broken);
        for (int k = 0; k < bonds.count; ++k) {
            a.push_back(oa(k));
            b.push_back(ob(k));
            br.push_back(obr(k));
        }
    }
    for (int p = 0; p < nl.npairs; ++p) {
        const int i = pi(p), j = pj(p);
        const PairRule& rule = hr(h.material(i) * nmat + h.material(j));
        if (rule.bond == 0 || (rule.bond == 2 && h.layer(i) != h.layer(j))) continue;
        if (h.body(i) >= 0 && h.body(j) >= 0) continue;
        if (h.id(i) < min_id && h.id(j) < min_id) continue;
        const double dx = h.x(j, 0) - h.x(i, 0), dy = h.x(j, 1) - h.x(i, 1);
        if (std::sqrt(dx * dx + dy * dy) - (h.radius(i) + h.radius(j)) < tolerance) {
            a.push_back(h.id(i));
            b.push_back(h.id(j));
            br.push_back(0);
        }
    }
    const int old_count = bonds.count;
    set_bonds(a, b, br, id_limit, bonds);
    return bonds.count - old_count;
}

View1<int> bonds_of_pairs(const State& s, const NeighbourList& nl, const Bonds& bonds)
{
    View1<int> pb("dem::bond::of_pair", nl.npairs);
    auto pi = nl.pair_i, pj = nl.pair_j;
    auto id = s.id;
    auto ba = bonds.a, bb = bonds.b;
    auto off = bonds.offset;
    auto broken = bonds.broken;
    const std::int64_t limit = static_cast<std::int64_t>(off.extent(0)) - 1;
    Kokkos::parallel_for(
        "dem::bond::of_pair", RangePolicy(0, nl.npairs), KOKKOS_LAMBDA(int p) {
            std::int64_t lo = id(pi(p)), hi = id(pj(p));
            if (lo > hi) {
                const std::int64_t t = lo;
                lo = hi;
                hi = t;
            }
            pb(p) = -1;
            if (lo >= limit) return;
            int first = off(lo), last = off(lo + 1);
            while (first < last) {  // bonds of one id are sorted by partner id
                const int mid = (first + last) / 2;
                if (bb(mid) < hi)
                    first = mid + 1;
                else
                    last = mid;
            }
            if (first < off(lo + 1) && bb(first) == hi && ba(first) == lo && !broken(first)) pb(p) = first;
        });
    return pb;
}

void break_unlisted_bonds(const NeighbourList& nl, const View1<int>& pair_bond, Bonds& bonds)
{
    if (bonds.count == 0) return;
    View1<int> listed("dem::bond::listed", bonds.count);
    Kokkos::parallel_for(
        "dem::bond::listed", RangePolicy(0, nl.npairs), KOKKOS_LAMBDA(int p) {
            if (pair_bond(p) >= 0) listed(pair_bond(p)) = 1;  // one pair per bond: no write conflict
        });
    auto broken = bonds.broken;
    Kokkos::parallel_for(
        "dem::bond::break_unlisted", RangePolicy(0, bonds.count), KOKKOS_LAMBDA(int k) {
            if (!listed(k)) broken(k) = 1;
        });
}

int count_broken(const Bonds& bonds)
{
    int n = 0;
    auto broken = bonds.broken;
    Kokkos::parallel_reduce(
        "dem::bond::count_broken", RangePolicy(0, bonds.count), KOKKOS_LAMBDA(int k, int& c) { c += broken(k); }, n);
    return n;
}

std::vector<std::pair<std::int64_t, std::int64_t>> intact_bond_ids(const Bonds& bonds)
{
    std::vector<std::pair<std::int64_t, std::int64_t>> ids;
    if (bonds.count == 0) return ids;
    const auto a = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bonds.a);
    const auto b = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bonds.b);
    const auto broken = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bonds.broken);
    for (int k = 0; k < bonds.count; ++k)
        if (!broken(k)) ids.emplace_back(a(k), b(k));
    return ids;
}

}  // namespace stratadem
