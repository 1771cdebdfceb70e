// Per-candidate state that must survive neighbour-list rebuilds and sphere removals (tangential springs,
// warm-start loads): kept as (key, value) pairs sorted by key while the lists are rebuilt, then put back
// on the candidates with the same key. Keys are PairList::key(sphere i, sphere j or wall index).
#pragma once

#include "MemoryUse.h"
#include "NeighborList.h"
#include "StateArchive.h"

#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace fnz::dem {

// A candidate's key under new sphere indices (key < 0: a sphere is gone), and whether its two spheres changed
// order: keys keep the smaller sphere index first.
struct RemappedKey {
    std::int64_t key = -1;
    bool swapped = false;
};

// The key of sphere pair (i, j) under oldToNew (either new order), or of sphere i with wall w.
inline RemappedKey remappedPairKey(const std::vector<int>& oldToNew, int i, int j)
{
    const int a = oldToNew[static_cast<std::size_t>(i)], b = oldToNew[static_cast<std::size_t>(j)];
    if (a < 0 || b < 0) return {};
    return {static_cast<std::int64_t>(PairList::key(std::min(a, b), std::max(a, b))), b < a};
}
inline RemappedKey remappedWallKey(const std::vector<int>& oldToNew, int i, int w)
{
    const int a = oldToNew[static_cast<std::size_t>(i)];
    return a < 0 ? RemappedKey{} : RemappedKey{static_cast<std::int64_t>(PairList::key(a, w)), false};
}

template <class T> class CarriedHistory {
public:
    // Keeps values[p] of every candidate p < count with active[p], under keyOf(p) (ascending in p), unless
    // remap() has already kept them under the new sphere indices.
    template <class KeyOf>
    void keep(std::size_t count, KeyOf keyOf, const std::vector<unsigned char>& active, const std::vector<T>& values)
    {
        if (carried_) return;
        keys_.clear();
        values_.clear();
        for (std::size_t p = 0; p < count && p < active.size(); ++p)
            if (active[p]) {
                keys_.push_back(keyOf(p));
                values_.push_back(values[p]);
            }
    }
    // After a removal or a reordering: keeps the active values under their new keys (newKeyOf(p).key < 0: a
    // sphere is gone); a pair whose spheres changed order (newKeyOf(p).swapped) keeps reversed(value), its
    // load seen from the other sphere.
    template <class NewKeyOf, class Reversed>
    void keepRemapped(std::size_t count, NewKeyOf newKeyOf, const std::vector<unsigned char>& active,
                      const std::vector<T>& values, Reversed reversed)
    {
        std::vector<std::pair<std::uint64_t, T>> entries;
        for (std::size_t p = 0; p < count && p < active.size(); ++p) {
            if (!active[p]) continue;
            const RemappedKey k = newKeyOf(p);
            if (k.key >= 0) entries.emplace_back(static_cast<std::uint64_t>(k.key), k.swapped ? reversed(values[p]) : values[p]);
        }
        std::sort(entries.begin(), entries.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
        keys_.clear();
        values_.clear();
        for (const auto& [k, v] : entries) {
            keys_.push_back(k);
            values_.push_back(v);
        }
        carried_ = true;
    }
    // The kept values on the new candidates (keys ascending in p): values[p] and active[p] set where the key
    // was kept, `fill` and 0 elsewhere; then forgets them.
    template <class KeyOf>
    void restore(std::size_t count, KeyOf keyOf, std::vector<T>& values, std::vector<unsigned char>& active, const T& fill)
    {
        values.assign(count, fill);
        active.assign(count, 0);
        std::size_t at = 0;
        for (std::size_t p = 0; p < count && at < keys_.size(); ++p) {
            const std::uint64_t k = keyOf(p);
            while (at < keys_.size() && keys_[at] < k) ++at;
            if (at < keys_.size() && keys_[at] == k) {
                values[p] = values_[at];
                active[p] = 1;
            }
        }
        keys_.clear();
        values_.clear();
        carried_ = false;
    }

    std::size_t memoryBytes() const { return capacityBytes(keys_, values_); }
    template <class IO> void fields(const std::string& name, const IO& io)
    {
        io(name + "Keys", keys_);
        io(name + "Values", values_);
        io(name + "Carried", carried_);
    }
    template <class IO> void fields(const std::string& name, const IO& io) const
    {
        io(name + "Keys", keys_);
        io(name + "Values", values_);
        io(name + "Carried", carried_);
    }
    bool consistent() const { return keys_.size() == values_.size(); }

private:
    std::vector<std::uint64_t> keys_;
    std::vector<T> values_;
    bool carried_ = false;
};

} // namespace fnz::dem
