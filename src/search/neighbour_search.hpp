#pragma once
/// \file Neighbour search: a cell grid that finds every ball pair and ball–wall pair within a skin.
#include <cstdint>
#include <utility>
#include <vector>

#include "core/vec3.hpp"
#include "model/contact_table.hpp"
#include "model/wall.hpp"

namespace crushlab {

class BallStore;

/// All ball pairs whose surfaces are closer than skin_m (|x1 − x2| < R1 + R2 + skin), sorted by the
/// ordered id pair (id of first, id of second) with id(first) < id(second). Uses a uniform cell grid of
/// cell size 2·R_max + skin; parallel over balls, deterministic.
std::vector<BallPair> find_ball_pairs(const BallStore& balls, double skin_m);

/// All ball–wall pairs whose gap is below skin_m, sorted by (ball id, wall index).
std::vector<WallPair> find_wall_pairs(const BallStore& balls, const std::vector<Wall>& walls,
                                      double skin_m);

/// O(N²) reference of find_ball_pairs, for tests.
std::vector<BallPair> brute_force_ball_pairs(const BallStore& balls, double skin_m);

/// Signed gap between a ball and a wall (negative: overlap) and the contact normal from the wall to
/// the ball; returns false when the ball is behind a finite wall.
bool ball_wall_gap(const Wall& w, const Vec3& centre, double radius, double& gap, Vec3& normal);

}  // namespace crushlab
