#include "model/contact_table.hpp"

#include <algorithm>

namespace crushlab {
namespace {

template <class Key>
bool key_less(const Key& a, const Key& b) {
    return a.first < b.first || (a.first == b.first && a.second < b.second);
}

/// Merges state from the old sorted entries into the new sorted ones: for each new entry finds the old
/// one with the same key (both sorted) and calls carry(new_index, old_index).
template <class OldKey, class NewKey, class Carry>
void merge_sorted(std::size_t old_n, OldKey old_key, std::size_t new_n, NewKey new_key, Carry carry) {
    std::size_t o = 0;
    for (std::size_t k = 0; k < new_n; ++k) {
        const auto nk = new_key(k);
        while (o < old_n && key_less(old_key(o), nk)) ++o;
        if (o < old_n && old_key(o) == nk) carry(k, o);
    }
}

}  // namespace

void BallContacts::rebuild(const std::vector<BallPair>& new_pairs, const std::vector<std::uint64_t>& ids) {
    const std::size_t n = new_pairs.size();
    std::vector<Vec3> new_shear(n), new_normal(n);
    std::vector<std::uint8_t> new_touching(n, 0);
    merge_sorted(
        size(), [&](std::size_t o) { return std::make_pair(ids[ball1[o]], ids[ball2[o]]); }, n,
        [&](std::size_t k) { return std::make_pair(ids[new_pairs[k].first], ids[new_pairs[k].second]); },
        [&](std::size_t k, std::size_t o) {
            new_shear[k] = shear_force[o];
            new_normal[k] = normal[o];
            new_touching[k] = touching[o];
        });
    ball1.resize(n);
    ball2.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        ball1[k] = new_pairs[k].first;
        ball2[k] = new_pairs[k].second;
    }
    shear_force = std::move(new_shear);
    normal = std::move(new_normal);
    touching = std::move(new_touching);
    force.assign(n, {});
    moment1.assign(n, {});
    moment2.assign(n, {});
    normal_force.assign(n, 0.0);
}

namespace {

/// Opens a default slot in v before each old position at[j] (ascending; equal positions keep their order),
/// moving the old entries up from the back: v grows by at.size() and no entry is copied twice.
template <class T>
void open_slots(std::vector<T>& v, const std::vector<std::uint32_t>& at) {
    const std::size_t old_n = v.size(), m = at.size();
    // Room for the deletions of many steps at once: an eighth more than needed when it must grow.
    if (v.capacity() < old_n + m) v.reserve(old_n + m + old_n / 8 + 64);
    v.resize(old_n + m);
    std::size_t end = old_n;
    for (std::size_t j = m; j-- > 0;) {
        const std::size_t begin = at[j];
        std::move_backward(v.begin() + static_cast<std::ptrdiff_t>(begin), v.begin() + static_cast<std::ptrdiff_t>(end),
                           v.begin() + static_cast<std::ptrdiff_t>(end + j + 1));
        v[begin + j] = T{};
        end = begin;
    }
}

}  // namespace

std::vector<std::uint32_t> BallContacts::insert(const std::vector<BallPair>& added, const std::vector<std::uint64_t>& ids) {
    const std::size_t old_n = size();
    const auto key = [&](std::size_t o) { return std::make_pair(ids[ball1[o]], ids[ball2[o]]); };
    // Where each new pair goes: the first old entry not below it (a binary search from the last one found).
    std::vector<std::uint32_t> at;
    std::vector<BallPair> pairs;
    std::size_t from = 0;
    for (const BallPair& p : added) {
        const auto k = std::make_pair(ids[p.first], ids[p.second]);
        std::size_t lo = from, hi = old_n;
        while (lo < hi) {
            const std::size_t mid = lo + (hi - lo) / 2;
            if (key_less(key(mid), k)) lo = mid + 1;
            else hi = mid;
        }
        from = lo;
        if (lo < old_n && key(lo) == k) continue;  // already there
        at.push_back(static_cast<std::uint32_t>(lo));
        pairs.push_back(p);
    }
    if (at.empty()) return {};
    open_slots(ball1, at); open_slots(ball2, at); open_slots(shear_force, at); open_slots(normal, at);
    open_slots(force, at); open_slots(moment1, at); open_slots(moment2, at); open_slots(normal_force, at);
    open_slots(touching, at);
    std::vector<std::uint32_t> placed(at.size());
    for (std::size_t j = 0; j < at.size(); ++j) {
        placed[j] = at[j] + static_cast<std::uint32_t>(j);
        ball1[placed[j]] = pairs[j].first;
        ball2[placed[j]] = pairs[j].second;
    }
    return placed;
}

void WallContacts::rebuild(const std::vector<WallPair>& new_pairs, const std::vector<std::uint64_t>& ids) {
    const std::size_t n = new_pairs.size();
    std::vector<Vec3> new_shear(n), new_normal(n);
    std::vector<double> new_reference(n, 0.0);
    std::vector<std::uint8_t> new_touching(n, 0);
    merge_sorted(
        size(), [&](std::size_t o) { return std::make_pair(ids[ball[o]], std::uint64_t{wall[o]}); }, n,
        [&](std::size_t k) { return std::make_pair(ids[new_pairs[k].first], std::uint64_t{new_pairs[k].second}); },
        [&](std::size_t k, std::size_t o) {
            new_shear[k] = shear_force[o];
            new_normal[k] = normal[o];
            new_reference[k] = reference_overlap[o];
            new_touching[k] = touching[o];
        });
    ball.resize(n);
    wall.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        ball[k] = new_pairs[k].first;
        wall[k] = new_pairs[k].second;
    }
    shear_force = std::move(new_shear);
    normal = std::move(new_normal);
    reference_overlap = std::move(new_reference);
    touching = std::move(new_touching);
    force.assign(n, {});
    moment.assign(n, {});
    energy.assign(n, 0.0);
}

void Adjacency::build(const BallContacts& c, std::size_t ball_count) {
    fill_pairs(c.ball1, c.ball2, ball_count, nullptr);
    firsts = {};  // the contacts' gather takes the side from the entries
}

void Adjacency::insert(const BallContacts& c, const std::vector<std::uint32_t>& added, std::size_t ball_count) {
    firsts = {};  // kept by the two-array build only
    if (added.empty()) return;
    // The old index of every contact after the j-th added one went up by j + 1: old index o is now
    // o + (the number of added contacts whose old insertion point added[j] − j is at or below o).
    std::vector<std::uint32_t> old_at(added.size());
    for (std::size_t j = 0; j < added.size(); ++j) old_at[j] = added[j] - static_cast<std::uint32_t>(j);
    const auto moved = [&](std::uint32_t entry) {
        const std::uint32_t o = entry >> 1;
        const auto shift = static_cast<std::uint32_t>(std::upper_bound(old_at.begin(), old_at.end(), o) - old_at.begin());
        return ((o + shift) << 1) | (entry & 1u);
    };
    // The new entries, by ball and then by entry (that is by contact index, the order of each ball's list).
    std::vector<std::pair<std::uint32_t, std::uint32_t>> fresh;
    fresh.reserve(2 * added.size());
    for (std::uint32_t q : added) {
        fresh.emplace_back(c.ball1[q], q << 1);
        fresh.emplace_back(c.ball2[q], (q << 1) | 1u);
    }
    std::sort(fresh.begin(), fresh.end());
    // From the last ball down, each list merged with its new entries into its place, which has moved up by
    // the new entries of the balls below it: nothing is overwritten before it is read.
    if (entries.capacity() < entries.size() + fresh.size())
        entries.reserve(entries.size() + fresh.size() + entries.size() / 8 + 64);
    entries.resize(entries.size() + fresh.size());
    std::size_t write = entries.size(), f = fresh.size();
    for (std::size_t i = ball_count; i-- > 0;) {
        const std::uint32_t begin = offsets[i], end = offsets[i + 1];
        offsets[i + 1] = static_cast<std::uint32_t>(write);
        if (f == 0) {  // no new entries below: the rest stays in place, with its indices moved
            for (std::uint32_t k = 0; k < end; ++k) entries[k] = moved(entries[k]);
            break;
        }
        std::size_t g = f;
        while (g > 0 && fresh[g - 1].first == i) --g;
        for (std::uint32_t r = end; r > begin; --r) {
            const std::uint32_t old = moved(entries[r - 1]);
            while (f > g && fresh[f - 1].second > old) entries[--write] = fresh[--f].second;
            entries[--write] = old;
        }
        while (f > g) entries[--write] = fresh[--f].second;
    }
}

void Adjacency::build(const std::vector<std::uint32_t>& first, const std::vector<std::uint32_t>& second,
                      std::size_t ball_count, const std::uint8_t* keep) {
    fill_pairs(first, second, ball_count, keep);
    firsts.resize(ball_count);
    for (std::size_t i = 0; i < ball_count; ++i) {
        std::uint32_t e = offsets[i];
        while (e < offsets[i + 1] && (entries[e] & 1u)) ++e;
        firsts[i] = e;
    }
}

void Adjacency::fill_pairs(const std::vector<std::uint32_t>& first, const std::vector<std::uint32_t>& second,
                           std::size_t ball_count, const std::uint8_t* keep) {
    offsets.assign(ball_count + 1, 0);
    for (std::size_t k = 0; k < first.size(); ++k) {
        if (keep != nullptr && !keep[k]) continue;
        ++offsets[first[k] + 1];
        ++offsets[second[k] + 1];
    }
    for (std::size_t i = 0; i < ball_count; ++i) offsets[i + 1] += offsets[i];
    entries.resize(offsets[ball_count]);
    std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
    // Pairs are sorted by (id1, id2): a ball's entries as second (partners of smaller id, in id
    // order) all come before its entries as first (partners of larger id, in id order).
    for (std::size_t k = 0; k < first.size(); ++k) {
        if (keep != nullptr && !keep[k]) continue;
        const auto idx = static_cast<std::uint32_t>(k);
        entries[fill[first[k]]++] = idx << 1;
        entries[fill[second[k]]++] = (idx << 1) | 1u;
    }
}

void Adjacency::build(const WallContacts& c, std::size_t ball_count) {
    offsets.assign(ball_count + 1, 0);
    for (std::size_t k = 0; k < c.size(); ++k) ++offsets[c.ball[k] + 1];
    for (std::size_t i = 0; i < ball_count; ++i) offsets[i + 1] += offsets[i];
    entries.resize(offsets[ball_count]);
    std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
    for (std::size_t k = 0; k < c.size(); ++k) entries[fill[c.ball[k]]++] = static_cast<std::uint32_t>(k);
}

}  // namespace crushlab
