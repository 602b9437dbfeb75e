#pragma once
//! \file disjoint_sets.hpp  Union-find with path halving (host only): the connected components of the
//! contact graph of a layer and of its bond graph. The representative of a set is its smallest index.
#include <algorithm>
#include <numeric>
#include <vector>

namespace stratadem {

struct DisjointSets {
    std::vector<int> parent;
    explicit DisjointSets(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
    int find(int a)
    {
        while (parent[a] != a) a = parent[a] = parent[parent[a]];
        return a;
    }
    void unite(int a, int b)
    {
        a = find(a), b = find(b);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
};

}  // namespace stratadem
