#include "kernels/guard_domain.hpp"

#include <climits>
#include <sstream>

namespace stratadem {

int first_outside(const State& s, const DomainBox& box)
{
    if (!box.enabled() || s.n == 0) return -1;
    const auto x = s.x;
    const auto body = s.body;
    const DomainBox b = box;
    int first = INT_MAX;
    Kokkos::parallel_reduce(
        "dem::guard::domain", RangePolicy(0, s.n),
        KOKKOS_LAMBDA(int i, int& m) {
            // written as "not inside" so that NaN counts as outside
            const bool inside = x(i, 0) >= b.x0 && x(i, 0) <= b.x1 && x(i, 1) >= b.y0 && x(i, 1) <= b.y1;
            if (body(i) < 0 && !inside && i < m) m = i;
        },
        Kokkos::Min<int>(first));
    return first == INT_MAX ? -1 : first;
}

std::string domain_violation(const State& s, const DomainBox& box)
{
    const int slot = first_outside(s, box);
    if (slot < 0) return {};
    const auto one = std::make_pair(slot, slot + 1);
    auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(s.id, one));
    auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(s.x, one, Kokkos::ALL));
    auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(s.v, one, Kokkos::ALL));
    std::ostringstream os;
    os.precision(9);
    os << "particle id " << id(0) << " at (" << x(0, 0) << ", " << x(0, 1) << ") m, velocity (" << v(0, 0) << ", "
       << v(0, 1) << ") m/s, left the domain guard.domain = [" << box.x0 << ", " << box.y0 << ", " << box.x1 << ", "
       << box.y1 << "] m; a wall is missing or the particle was thrown out";
    return os.str();
}

}  // namespace stratadem
