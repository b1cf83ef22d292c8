#pragma once
// Graph-based laser SLAM in the Karto/Cartographer family: each scan matched against the active
// submap (correlative search, then Ceres), submaps of a fixed number of scans, loop closure by
// branch-and-bound search against finished submaps with a score threshold, and the SE(2) pose
// graph of `optimize` (Levenberg-Marquardt, Huber loss on loop edges); last, a refinement of that
// graph by pairwise scan matching (PairRefineOptions). Inside, the front end
// (src/local_trajectory), the loop closure with the optimisation (src/loop_closure) and the
// refinement (src/pair_refinement) are classes of their own; RunLaserSlam drives them.
//
// Frames: poses are T_map_laser in the plane; the map frame is the first scan's laser frame unless
// an initial pose is given.

#include <optional>
#include <string>
#include <vector>

#include "headway/core/pose.hpp"
#include "headway/core/pose_graph.hpp"
#include "headway/core/progress.hpp"
#include "headway/core/scan.hpp"

namespace headway::laser {

// Global refinement after the last optimisation, by pairwise scan matching (Lu & Milios 1997):
// each node is matched by point-to-line ICP against its successor and its nearest nodes, and the
// graph of those relative poses, beside the front end's edges, is optimised. A submap is a
// blurred sum of 40 scans; the pairs make the map consistent at the scale of single scans.
struct PairRefineOptions {
  bool enabled = true;
  int rounds = 1;  // pair search, ICP and optimisation, each from the latest poses
  // The front end's edges between consecutive nodes stay beside the successor's ICP edge: they
  // hold the directions a scan pair cannot see (along a featureless corridor). With
  // calibrate_odometry they stay whatever this says (with their scan-match share only).
  bool keep_odometry = true;
  double max_range = 20.0;      // metres; farther returns are not matched
  double radius = 4.0;          // metres between two nodes' origins for a pair
  int max_pairs = 30;           // per node besides its successor, the nearest first
  double match_distance = 0.3;  // metres, ICP correspondence gate
  double normal_radius = 1.0;   // metres: a normal is fitted to the nearest points this near ...
  // ... this many of them (with the point itself). A 2D laser's range noise (1 cm) tilts a normal
  // fitted to 5 points 10-20 cm apart by several degrees: along a featureless corridor the tilt
  // reads as evidence along the walls, and 30 such pairs a node pulled the simulated ring 1.9 %
  // short with unbiased odometry (40 points within 1 m: 0.6 %; docs/maps.md).
  int normal_neighbours = 5;
  // Metres, RMS of those points about their line: farther, they lie on a corner or clutter and
  // give no normal (0: no limit). Twice the range noise of a 2D laser.
  double max_normal_rms = 0.0;
  // Metres (0: off): the neighbourhood then doubles (10, 20, 40 ... points within normal_radius)
  // while its points stay within this RMS of their line, and the widest such fit gives the
  // normal, so that a long wall's normal averages the range noise out and a short surface keeps
  // its few points (0.02: twice the range noise). With 5-point normals alone the pairs shrank a
  // simulated 160 m corridor by 3.4 % from exact odometry; grown, by 0.1 % (docs/maps.md).
  double normal_grow_rms = 0.02;
  // ICP matches only the source returns the target scan could have seen: inside the wedge of
  // bearings its returns span (a beam's spacing wider either side) and within max_range of its
  // origin. Outside, a return has no counterpart, and the nearest return it would be matched to
  // is the last one the target saw before its field of view (or range) ends: each such return
  // then pulls toward that one return's range noise, many times over. With a 180-degree scanner
  // two scans facing opposite ways along a corridor share only the walls between them, and the
  // returns behind the other scanner are half of what each sees: on the simulated 160 m
  // corridor those pairs came out up to 1.4 degrees off in heading (0.8 degrees from the true
  // pose itself) and the map 0.3-0.7 % long; with this, ATE 0.23 / 0.38 / 0.54 -> 0.07 / 0.23 /
  // 0.34 m (odometry seeds 1-3), the real logs' mean relations within 2 mm (docs/maps.md).
  bool visible_only = true;
  double min_overlap = 0.5;           // fraction of a scan's points with a correspondence
  double max_rms = 0.05;              // metres, point-to-line residual of an accepted pair
  double max_correction_xy = 0.5;     // metres an accepted pair may move from the estimate
  double max_correction_theta = 0.1;  // radians
  double sigma = 0.02;  // metres, per point-to-line residual (ICP's Huber weight at 1.5 sigma)
  double effective_points = 30.0;  // a full scan pair counts as this many independent points
  double loss_scale = 3.0;         // Huber on non-consecutive pairs, in sigmas
  // A pair keeps only the directions it pins better than this many independent returns would
  // (each at sigma; for the heading, at 1 m); 0: all. Along a featureless corridor ICP slides to
  // where the two scans' sparse returns line up, which is where they were taken from the same
  // place: kept, that shrank a simulated 160 m corridor by 3-5 %. Where the translation block of
  // its matrix (what the normals see with the heading held) pins a direction by less, no
  // information is kept along that direction either: the generalised eigenvector dropped above
  // mixes in a little heading where a niche's returns couple the two, and what was kept across a
  // corridor then still held its length where the initial guess had put it.
  double min_evidence_returns = 1.0;
  // Returns' worth, as min_evidence_returns: ICP's Gauss-Newton step moves the pose only along
  // the eigenvectors of its weighted J^T J that pin it by at least this much, and keeps the
  // initial pose along the rest (Zhang, Kaess & Singh's solution remapping); 0: every direction.
  // Along a featureless corridor accurate normals pin nothing, and an unremapped step slid as far
  // as the returns' sampling led it. A direction that a niche pins only weakly is still followed
  // to where it leads: held at the guess (remapped at one return's worth), its error reached the
  // directions kept through their coupling with the heading (docs/maps.md).
  double step_evidence_returns = 0.01;
  // With odometry: estimate its calibration with the poses (Kümmerle et al., IROS 2011): its
  // scale and its heading bias per metre, shared by every step (backend::OdometryCalibration,
  // prior from the front end's odometry motion model). Consecutive nodes then keep the front
  // end's edge with only its scan matches' information, and the odometry's step through the
  // calibration beside it. Where corners pin the motion (the simulated ring, the branches) the
  // scale comes out within 0.1 % of the truth from odometry 5 % long and 0.7 % from 5 % short;
  // along a 160 m corridor pinned only by niches, within 0-1.6 %. With the grown normals and the
  // pairs' blind directions dropped, the floor plans' ATE stays within 0.03-0.82 m whether the
  // odometry is 5 % long, of the right scale or 5 % short, where before the map followed the
  // odometry's scale error (0.08-2.9 m; docs/maps.md). false: the odometry counts only in the
  // front end.
  bool calibrate_odometry = true;
  // With the calibration: the odometry edges' covariance (the motion model's) scaled to what the
  // calibrated odometry does in this log, from its mean whitened residual at the first optimum
  // (one step of Helmert's variance component estimation), then optimised again; only ever
  // tightened, at most 10x in standard deviation. The benchmark's odometry (2 % white noise)
  // came out at 0.16 of the model's 10 %; pinned where the walls pin it, the odometry then
  // carries the scale along the featureless stretches: simulated ring +5 %, seed 1, ATE 0.066 ->
  // 0.038 m, 160 m corridor 0.82 -> 0.23 m, the simulated roadway 0.065 -> 0.059 m
  // (docs/maps.md).
  bool estimate_odometry_noise = true;
};

// Standard deviations of one motion step of the prediction, growing with the step's length
// (metres) and rotation (radians).
struct MotionModelOptions {
  double translation_per_metre = 0.1;  // slip and scale error, fraction of the distance
  double translation_floor = 0.01;     // metres per step: stamp jitter, vibration
  double rotation_per_metre = 0.05;    // radians per metre driven (about 3 deg/m)
  double rotation_per_radian = 0.05;   // fraction of the step's own rotation
  double rotation_floor = 0.005;       // radians per step
};

// How a scan match is weighed against the motion prediction (a Kalman update in the submap
// frame). The match's information is the Hessian of its cost (the capped distance of each return
// to the submap's walls) at the solution: along a featureless corridor it is flat, and there the
// prediction is kept instead of wherever the matcher slid (Zhang, Kaess & Singh, ICRA 2016). A
// match whose offset from the prediction the two uncertainties cannot explain is refused: the
// scan is carried by the prediction, whose uncertainty then grows until a match is accepted.
struct FrontEndOptions {
  // "false": the match replaces the prediction whatever it constrains. "true": fused as above.
  // Fused, a simulated 160 m corridor maps with 0.35-0.55 m ATE (odometry seeds 1-3) instead of
  // 34 m and the simulated 120 m roadway with 0.11 m instead of 0.81 m, but mit-csail-raw's raw
  // odometry breaks the gate (its jumps exceed the motion model: 347 scans refused, a skewed
  // map) and the corrected logs are no better (docs/maps.md). "auto" (the default): fused when
  // an odometry prior is given and at least `fuse_auto_share` of the scans are degenerate by
  // their own geometry (internal::CountDegenerateScans: their normals pin some direction by less
  // than one return's worth), that is when the log is mostly a featureless corridor.
  std::string fuse = "auto";
  // Share of degenerate scans from which "auto" fuses. Measured: 2-31 % on the twelve shared
  // real logs (aces 31 %, intel 24 %, orebro 24 %), 65-94 % in the simulated floor plans and 73 %
  // on the simulated roadway, 0 % on the short roadways (`small`, `dark`: the face and the end
  // wall stay in view); one half lies in the gap, 19 points from either side.
  double fuse_auto_share = 0.5;
  // A return's distance to the submap's wall, standard deviation: range noise of a 2D laser
  // (1-3 cm) and the submap's 5 cm cells.
  double point_sigma = 0.03;
  // A full scan counts as at most this many independent returns: neighbouring beams see the same
  // wall, whose place in the submap is uncertain as a whole (as refine.effective_points).
  double effective_points = 30.0;
  // Degrees: returns on a surface seen more obliquely than this from its normal, or without
  // enough neighbours for one, are not matched (they are still inserted). 89: only isolated
  // returns go. 80 also drops the grazing returns far along a corridor's walls, whose hits lie
  // metres apart so that the submap holds the wall as dots that a new scan matches best where
  // it did not move; that helped the front end alone in a simulated corridor (ATE 4.2 -> 1.1 m)
  // but cost accuracy on the real logs (docs/maps.md).
  double max_incidence = 89.0;
  // A return's normal counts as evidence (in the match's information, in the front end and in
  // the loops) only where the returns it was fitted to lie within this many times the scan's
  // median line-fit RMS of their line. The median is the laser's own range noise as this scan's
  // walls show it; a fit across a niche's or a corner's edge lies farther, and its tilted normal
  // read as evidence along the wall: on the simulated ring (odometry seed 3) loops 2.3-3 m off
  // along a side were kept and the worst relation was 2.8 m. The return is still matched.
  // 0: every normal counts.
  double normal_fit_ratio = 2.0;
  // With odometry: estimate the odometry's heading bias per metre driven (the systematic error
  // of unequal wheel diameters, Borenstein & Feng's UMBmark) from the matched scans' turns, and
  // take it out of each step's prediction. Off: on the simulated roadway the front end got
  // better with it and the final map worse (ATE 0.08-0.12 -> 0.11-0.20 m, three scenes); on the
  // floor plans' corridors and freiburg-campus it helped (docs/maps.md).
  bool heading_bias = false;
  // Mahalanobis gate on the match's offset from the prediction, chi-square with 3 degrees of
  // freedom: 16.27 refuses one consistent match in a thousand.
  double gate = 16.27;
  MotionModelOptions odometry;  // with an odometry prior
  // Without one: constant velocity, which people and machines break by starting and stopping.
  MotionModelOptions constant_velocity{0.5, 0.05, 0.5, 0.5, 0.05};
};

struct SlamOptions {
  double resolution = 0.05;      // submap cells, metres
  double max_range = 30.0;       // metres; farther returns and no-returns only clear
  double min_range = 0.1;        // metres
  double no_return_range = 5.0;  // metres a beam without return clears in submaps
  int scans_per_submap = 40;     // insertions before a submap is finished
  // Motion filter: a scan becomes a node (inserted, in the graph) when it moved this far from
  // the last node (metres, radians) or this much time passed (seconds).
  double node_translation = 0.1;
  double node_rotation = 0.05;
  double node_seconds = 5.0;
  // With odometry, "true": match only the scans that will be nodes (the odometry's motion since
  // the last node reaches a node threshold); the others take the odometry's pose relative to the
  // previous scan, as Karto's minimum travel distance, and are left out of the grid (mapped, they
  // blur its walls by the odometry's error: on the simulated roadway 94.7 -> 84.6 % of the true
  // walls within a cell, seed 1). "false": every scan is matched and mapped. "auto" (the
  // default): "true" when the odometry's motion filter makes fewer than half of the scans nodes,
  // that is when most of the matching would go to scans that will not be nodes (a dense log: the
  // simulated roadway's 20 Hz at 1.35 cm a scan, 13 % nodes; the shared real logs 79-100 %, the
  // simulated floor plans 97-100 %). Between two nodes 0.1 m apart the odometry errs by about
  // 2 cm (front_end.odometry), under half a 5 cm cell.
  std::string match_nodes_only = "auto";
  // Front end: correlative window around the prediction, then Ceres.
  double search_linear = 0.15;      // metres
  double search_angular = 0.09;     // radians (about 5 degrees)
  double translation_weight = 0.1;  // Ceres pull toward the correlative result, per metre
  double rotation_weight = 0.1;     // ... per radian
  // Ceres on the distance to the nearest occupied cell capped at this (metres; the likelihood
  // field), or 0 for Cartographer's cost on the interpolated probabilities.
  double refine_distance_cap = 0.3;
  // Submap sensor model, and the probability an unseen cell counts as when tracking (neutral:
  // a scan reaching past what the submap saw is not pulled back into it).
  double prob_hit = 0.7;
  double prob_miss = 0.4;
  double unknown = 0.5;
  // Loop closure.
  bool loop_closure = true;
  int loop_every = 3;                // try every n-th node
  double loop_search_radius = 15.0;  // metres between the node and a submap's centre
  int loop_max_submaps = 20;         // searched per node, the nearest first; 0: all in radius
  // Branch-and-bound window: grows with the path driven between the submap and the node (the
  // front end's drift), from the minimum to the maximum; a corridor driven straight through is
  // not searched metres along itself.
  double loop_linear = 4.0;              // metres, at most
  double loop_angular = 0.35;            // radians (about 20 degrees), at most
  double loop_linear_per_metre = 0.1;    // metres of window per metre driven
  double loop_angular_per_metre = 0.01;  // radians of window per metre driven
  double loop_linear_min = 0.3;
  double loop_angular_min = 0.05;
  // The linear window's growth per metre from the loops kept so far instead (three times their
  // median correction per metre driven, at least 0.01 m a metre, at most loop_linear_per_metre,
  // after five loops): where the estimate has shown it drifts little, a wide loop_linear no
  // longer searches metres away (docs/maps.md).
  bool loop_window_from_loops = false;
  // The path a window grows with also ends at the kept loops nearest the node and the submap:
  // the metres driven since the node's last anchoring loop plus the submap's distance from its
  // nearest one along the path (whichever of that and the path since the submap's own anchor is
  // shorter). A loop that pins its node in every direction to a third of loop_linear_min pins
  // the estimate there, so only the unanchored stretches on either side add drift. False: the
  // path since the submap's anchor alone, which counted 600-900 m for loops whose correction
  // was centimetres (docs/maps.md).
  bool loop_window_path = true;
  double loop_min_score = 0.65;  // mean probability of the scan's cells ...
  double loop_unknown = 0.5;     // ... unseen cells counting as this (no evidence)
  // The threshold is the lower of loop_min_score and the front end's mean match score so far.
  bool loop_score_from_front_end = false;
  // A loop's scan must overlap what the submap saw (fraction of its points on observed cells),
  // and its origin must lie in the submap's observed free space.
  double loop_min_overlap = 0.6;
  int loop_levels = 7;    // branch-and-bound depth
  int loop_points = 120;  // scan points the search uses (every n-th)
  // A loop is accepted when another found within the last `loop_confirm_nodes` nodes implies
  // the same correction of the estimate (within these metres / radians): places that alias
  // (a corridor matched metres along itself) do not agree from node to node.
  int loop_confirm_nodes = 12;
  double loop_consistency_xy = 0.2;
  double loop_consistency_theta = 0.035;
  int optimize_every = 40;  // nodes between optimisations when new loops exist
  // Edge uncertainty (standard deviations, metres and radians).
  // With front_end.fuse: the floor of a front-end edge's uncertainty along what the scan match
  // constrains (the submap's own drift from node to node); the odometry adds the rest.
  double odometry_sigma_xy = 0.02, odometry_sigma_theta = 0.005;
  double loop_sigma_xy = 0.05, loop_sigma_theta = 0.01;
  // Robust loss on loop edges, at loop_loss_scale sigmas: cauchy (redescending: a wrong loop's
  // pull fades as it disagrees more) or huber (its pull stays constant). With 10 % of the loops
  // of the simulated ring replaced by wrong ones (1-5 m, up to 0.5 rad off), the relation error
  // grew 1.43x under Huber and 1.01x under Cauchy.
  std::string loop_loss = "cauchy";
  double loop_loss_scale = 3.0;  // in sigmas
  // After each optimisation, loops whose whitened residual exceeds this many sigmas disagree
  // with the rest of the graph: they are removed and the graph optimised again.
  double loop_reject_sigmas = 5.0;
  PairRefineOptions refine;
  // Memory the submaps may hold (GB; 0: half the machine's physical memory); beyond it the
  // run stops with an error instead of exhausting the machine. The shared logs need under 2 GB;
  // a front end that lost track spreads its submaps over hundreds of metres.
  double max_memory_gb = 0.0;
  int threads = 0;  // loop searches and refinement pairs in parallel; 0 = all cores
  FrontEndOptions front_end;

  // Throws nothing; `why` gets the first reason they are invalid.
  bool IsValid(std::string* why) const;
};

template <typename Io>
void Fields(Io& io, MotionModelOptions& o) {
  io.Field("translation_per_metre", o.translation_per_metre);
  io.Field("translation_floor", o.translation_floor);
  io.Field("rotation_per_metre", o.rotation_per_metre);
  io.Field("rotation_per_radian", o.rotation_per_radian);
  io.Field("rotation_floor", o.rotation_floor);
}

template <typename Io>
void Fields(Io& io, FrontEndOptions& o) {
  io.Field("fuse", o.fuse);
  io.Field("fuse_auto_share", o.fuse_auto_share);
  io.Field("heading_bias", o.heading_bias);
  io.Field("point_sigma", o.point_sigma);
  io.Field("effective_points", o.effective_points);
  io.Field("max_incidence", o.max_incidence);
  io.Field("normal_fit_ratio", o.normal_fit_ratio);
  io.Field("gate", o.gate);
  io.Section("odometry");
  Fields(io, o.odometry);
  io.EndSection();
  io.Section("constant_velocity");
  Fields(io, o.constant_velocity);
  io.EndSection();
}

template <typename Io>
void Fields(Io& io, PairRefineOptions& o) {
  io.Field("enabled", o.enabled);
  io.Field("rounds", o.rounds);
  io.Field("keep_odometry", o.keep_odometry);
  io.Field("max_range", o.max_range);
  io.Field("radius", o.radius);
  io.Field("max_pairs", o.max_pairs);
  io.Field("match_distance", o.match_distance);
  io.Field("normal_radius", o.normal_radius);
  io.Field("normal_neighbours", o.normal_neighbours);
  io.Field("max_normal_rms", o.max_normal_rms);
  io.Field("normal_grow_rms", o.normal_grow_rms);
  io.Field("visible_only", o.visible_only);
  io.Field("min_overlap", o.min_overlap);
  io.Field("max_rms", o.max_rms);
  io.Field("max_correction_xy", o.max_correction_xy);
  io.Field("max_correction_theta", o.max_correction_theta);
  io.Field("sigma", o.sigma);
  io.Field("effective_points", o.effective_points);
  io.Field("loss_scale", o.loss_scale);
  io.Field("min_evidence_returns", o.min_evidence_returns);
  io.Field("step_evidence_returns", o.step_evidence_returns);
  io.Field("calibrate_odometry", o.calibrate_odometry);
  io.Field("estimate_odometry_noise", o.estimate_odometry_noise);
}

template <typename Io>
void Fields(Io& io, SlamOptions& o) {
  io.Field("resolution", o.resolution);
  io.Field("max_range", o.max_range);
  io.Field("min_range", o.min_range);
  io.Field("no_return_range", o.no_return_range);
  io.Field("scans_per_submap", o.scans_per_submap);
  io.Field("node_translation", o.node_translation);
  io.Field("node_rotation", o.node_rotation);
  io.Field("node_seconds", o.node_seconds);
  io.Field("match_nodes_only", o.match_nodes_only);
  io.Field("search_linear", o.search_linear);
  io.Field("search_angular", o.search_angular);
  io.Field("translation_weight", o.translation_weight);
  io.Field("rotation_weight", o.rotation_weight);
  io.Field("refine_distance_cap", o.refine_distance_cap);
  io.Field("prob_hit", o.prob_hit);
  io.Field("prob_miss", o.prob_miss);
  io.Field("unknown", o.unknown);
  io.Field("loop_closure", o.loop_closure);
  io.Field("loop_every", o.loop_every);
  io.Field("loop_search_radius", o.loop_search_radius);
  io.Field("loop_max_submaps", o.loop_max_submaps);
  io.Field("loop_linear", o.loop_linear);
  io.Field("loop_angular", o.loop_angular);
  io.Field("loop_linear_per_metre", o.loop_linear_per_metre);
  io.Field("loop_angular_per_metre", o.loop_angular_per_metre);
  io.Field("loop_linear_min", o.loop_linear_min);
  io.Field("loop_angular_min", o.loop_angular_min);
  io.Field("loop_window_from_loops", o.loop_window_from_loops);
  io.Field("loop_window_path", o.loop_window_path);
  io.Field("loop_min_score", o.loop_min_score);
  io.Field("loop_unknown", o.loop_unknown);
  io.Field("loop_score_from_front_end", o.loop_score_from_front_end);
  io.Field("loop_min_overlap", o.loop_min_overlap);
  io.Field("loop_levels", o.loop_levels);
  io.Field("loop_points", o.loop_points);
  io.Field("loop_confirm_nodes", o.loop_confirm_nodes);
  io.Field("loop_consistency_xy", o.loop_consistency_xy);
  io.Field("loop_consistency_theta", o.loop_consistency_theta);
  io.Field("optimize_every", o.optimize_every);
  io.Field("odometry_sigma_xy", o.odometry_sigma_xy);
  io.Field("odometry_sigma_theta", o.odometry_sigma_theta);
  io.Field("loop_sigma_xy", o.loop_sigma_xy);
  io.Field("loop_sigma_theta", o.loop_sigma_theta);
  io.Field("loop_loss", o.loop_loss);
  io.Field("loop_loss_scale", o.loop_loss_scale);
  io.Field("loop_reject_sigmas", o.loop_reject_sigmas);
  io.Field("max_memory_gb", o.max_memory_gb);
  io.Section("refine");
  Fields(io, o.refine);
  io.EndSection();
  io.Field("threads", o.threads);
  io.Section("front_end");
  Fields(io, o.front_end);
  io.EndSection();
}

struct SlamStats {
  std::size_t scans = 0, nodes = 0, submaps = 0;
  // How the front end placed the scans after the first: by an accepted match that constrains
  // every direction, by one degenerate along some direction (the prediction kept there), by the
  // prediction alone (the match refused by the gate), or unmatched (match_nodes_only).
  std::size_t scans_matched = 0, scans_degenerate = 0, scans_odometry = 0, scans_unmatched = 0;
  // Whether the front end fused (front_end.fuse, resolved), and with "auto" how many scans were
  // degenerate by their own geometry (SIZE_MAX when that was not counted).
  bool fused = false;
  // Whether only the nodes were matched (match_nodes_only, resolved), and with "auto" how many
  // scans the odometry's motion filter made nodes (SIZE_MAX when that was not counted).
  bool matched_nodes_only = false;
  std::size_t odometry_nodes = static_cast<std::size_t>(-1);
  double odometry_heading_bias = 0.0;  // front_end.heading_bias's final estimate, rad per metre
  std::size_t scans_degenerate_geometry = static_cast<std::size_t>(-1);
  std::size_t loop_searches = 0, loop_candidates = 0, loops = 0, loops_rejected = 0;
  std::size_t loops_gated = 0;    // candidates the drift since the submap's anchor cannot explain
  std::size_t loops_on_edge = 0;  // candidates whose optimum lay on the search window's edge
  double loop_window_sum = 0.0;   // metres: the linear windows of the loop_searches, summed
  // Nodes off the loop_every rhythm searched only against the submaps of candidates awaiting
  // confirmation.
  std::size_t loop_confirm_searches = 0;
  std::size_t optimizations = 0;
  std::size_t refine_pairs = 0;  // ICP edges of the refinement's last round
  // With refine.calibrate_odometry and odometry: the odometry's calibration found (true step =
  // scale x its translation, its rotation + heading_per_metre x its distance).
  bool odometry_calibrated = false;
  double odometry_scale = 1.0, odometry_heading_per_metre = 0.0;
  double odometry_noise_share = 1.0;  // refine.estimate_odometry_noise: found / modelled sigma
  double mean_match_score = 0.0;
  double seconds_matching = 0.0, seconds_loops = 0.0, seconds_optimizing = 0.0,
         seconds_refining = 0.0;
  double seconds_total = 0.0;
};

struct SlamResult {
  std::vector<core::Pose2> poses;  // T_map_laser of every scan, in input order
  // Nodes (vertex id = scan index) and edges: the front end's odometry edges, and the
  // refinement's pair edges, or the loop edges when the refinement is off.
  core::PoseGraph2 graph;
  std::vector<std::pair<int, int>> loops;  // (submap reference node, node), kept ones
  SlamStats stats;
};

// `odometry` (optional, one per scan): the laser's odometry pose at the scan; without it the
// motion is predicted at constant velocity. Scans must be in time order.
// `progress` hears of each scan matched.
SlamResult RunLaserSlam(const std::vector<core::LaserScan>& scans,
                        const std::vector<core::Pose2>* odometry, const SlamOptions& options = {},
                        const core::ProgressFn& progress = {});

}  // namespace headway::laser
