#include "model/contact_table.hpp"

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

void BallContacts::insert(const std::vector<BallPair>& added, const std::vector<std::uint64_t>& ids) {
    if (added.empty()) return;
    const std::size_t n = size() + added.size();
    BallContacts merged;
    merged.ball1.reserve(n); merged.ball2.reserve(n); merged.shear_force.reserve(n); merged.normal.reserve(n);
    merged.force.reserve(n); merged.moment1.reserve(n); merged.moment2.reserve(n); merged.normal_force.reserve(n);
    merged.touching.reserve(n);
    auto take = [&](std::size_t o) {
        merged.ball1.push_back(ball1[o]); merged.ball2.push_back(ball2[o]);
        merged.shear_force.push_back(shear_force[o]); merged.normal.push_back(normal[o]);
        merged.force.push_back(force[o]); merged.moment1.push_back(moment1[o]); merged.moment2.push_back(moment2[o]);
        merged.normal_force.push_back(normal_force[o]); merged.touching.push_back(touching[o]);
    };
    auto add = [&](const BallPair& p) {
        merged.ball1.push_back(p.first); merged.ball2.push_back(p.second);
        merged.shear_force.emplace_back(); merged.normal.emplace_back(); merged.force.emplace_back();
        merged.moment1.emplace_back(); merged.moment2.emplace_back(); merged.normal_force.push_back(0.0);
        merged.touching.push_back(0);
    };
    std::size_t o = 0;
    for (const BallPair& p : added) {
        const auto key = std::make_pair(ids[p.first], ids[p.second]);
        while (o < size() && key_less(std::make_pair(ids[ball1[o]], ids[ball2[o]]), key)) take(o++);
        if (o < size() && std::make_pair(ids[ball1[o]], ids[ball2[o]]) == key) continue;  // already there
        add(p);
    }
    while (o < size()) take(o++);
    *this = std::move(merged);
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

void Adjacency::build(const BallContacts& c, std::size_t ball_count) { build(c.ball1, c.ball2, ball_count); }

void Adjacency::build(const std::vector<std::uint32_t>& first, const std::vector<std::uint32_t>& second,
                      std::size_t ball_count) {
    offsets.assign(ball_count + 1, 0);
    for (std::size_t k = 0; k < first.size(); ++k) {
        ++offsets[first[k] + 1];
        ++offsets[second[k] + 1];
    }
    for (std::size_t i = 0; i < ball_count; ++i) offsets[i + 1] += offsets[i];
    entries.resize(offsets[ball_count]);
    std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
    // Pairs are sorted by (id1, id2): a ball's entries as second (partners of smaller id, in id
    // order) all come before its entries as first (partners of larger id, in id order).
    for (std::size_t k = 0; k < first.size(); ++k) {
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
