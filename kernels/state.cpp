#include "kernels/state.hpp"

#include <type_traits>

namespace stratadem {

void State::resize(int new_n)
{
    for_each_array(*this, [new_n](auto& view, const char* label) {
        using V = std::decay_t<decltype(view)>;
        if (view.data() == nullptr)
            view = V(std::string(label), new_n);
        else
            Kokkos::resize(view, new_n);
    });
    n = new_n;
}

HostState to_host(const State& s)
{
    HostState h;
    h.n = s.n;
    State src = s;  // shallow copy of the views (they are reference-counted handles)
    for_each_array_pair(src, h, [](auto& view, auto& mirror) {
        mirror = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), view);
    });
    return h;
}

void from_host(const HostState& h, State& s)
{
    if (s.n != h.n || s.x.data() == nullptr) s.resize(h.n);
    HostState src = h;
    for_each_array_pair(s, src, [](auto& view, auto& mirror) { Kokkos::deep_copy(view, mirror); });
}

}  // namespace stratadem
