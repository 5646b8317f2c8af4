// The shape of one traced arc of the raster stage's polygonizer (raster/polygonize.cpp): the points it keeps, its
// walls fitted through the cracks they replace, jogs and chamfers removed, walls made parallel or orthogonal to a
// direction. Each works on the arc's points alone; the arc's two ends (its nodes) never move.
#pragma once

#include <cstddef>
#include <vector>

#include "core/kernel.h"

namespace citymorph::raster {

// The points a polyline keeps within `tolerance` (indices, both ends among them): as few as it allows, or
// Douglas-Peucker's.
std::vector<std::size_t> kept_points(const std::vector<Point>& pts, double tolerance, bool fewest);

// Drops the points of a polyline (not its ends) that lie on the segment between the point kept before them and the
// next one, to within a micrometre: exactly, or as a point recovered onto a source wall between two corners on that
// wall does (its coordinates rounded), which would otherwise stay as a corner that turns by nothing.
void drop_collinear(std::vector<Point>& pts, std::vector<long>& ids);

// Moves each simplified corner from the traced point it kept to where the walls on either side, each fitted to
// the traced points it stands for (least squares, through the middle of a staircase), meet: a wall kept from
// point to point lies on one side of the cracks it replaces, so on a convex run every wall cuts inwards. The
// walls at the arc's ends keep passing through its nodes. A corner moves only where its walls meet at a clear
// angle, within `tolerance` of the point it kept.
void fit_walls(const std::vector<Point>& raw, const std::vector<std::size_t>& kept, std::vector<Point>& pts,
               double tolerance);

// Regularises walls around short pieces between two longer walls. A jog (the walls near-parallel, going the same
// way, the piece up to `tolerance` long): the shorter wall moves onto the line of the longer one where the next
// wall lets it, otherwise one slanted piece cuts the jog. A chamfer (the walls at a clear angle): the corner where
// the two wall lines meet replaces the piece when that corner is within `tolerance` of it, as far as the arcs' own
// simplification may move a wall (a chamfer across a right angle up to twice the tolerance long). Arc ends
// (nodes) never move.
std::size_t remove_jogs(std::vector<Point>& pts, std::vector<long>& ids, double tolerance, long& fresh_id);

// Regularises an arc's walls: a wall within `max_angle` (radians) of one of `directions` (modulo 90 degrees), and
// short enough that turning it about its middle moves its ends at most `max_shift`, takes that direction exactly.
// Consecutive walls that take the same direction become one, through the length-weighted middle of what it
// replaces (the first and the last through the arc's ends, which never move); the corners are where the new wall
// lines meet. Returns how many walls turned; none (the points unchanged) when a corner would move more than
// `max_move`, two wall lines would meet at a glancing angle, or a wall would turn round.
std::size_t regularise(std::vector<Point>& pts, std::vector<long>& ids, const std::vector<double>& directions,
                       double max_angle, double max_shift, double max_move, long& fresh_id);

}  // namespace citymorph::raster
