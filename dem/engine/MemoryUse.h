// Bytes held by the engine's arrays (their capacities), for the run summary's memory line: what a sphere
// costs and where (dem/README.md, "Memory").
#pragma once

#include <cstddef>

namespace fnz::dem {

// Sum of capacity() x element size over the vectors (or anything with capacity() and value_type).
template <class... V> std::size_t capacityBytes(const V&... v)
{
    return (std::size_t{0} + ... + (v.capacity() * sizeof(typename V::value_type)));
}

// Empties the vectors and gives their memory back (clear() keeps the capacity).
template <class... V> void releaseArrays(V&... v) { (V().swap(v), ...); }

// The DEM's arrays by owner, bytes.
struct MemoryUse {
    std::size_t store = 0;      // ParticleStore: spheres, fibers, bonds
    std::size_t engine = 0;     // the engine's per-sphere and per-fiber arrays and scratch
    std::size_t candidates = 0; // contact candidates: neighbour list (pairs, incidence, cells), wall candidates
    std::size_t law = 0;        // the contact law's per-pair and per-wall-candidate arrays and histories
    std::size_t total() const { return store + engine + candidates + law; }
};

} // namespace fnz::dem
