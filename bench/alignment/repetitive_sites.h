#pragma once
// bench_alignment --repetitive [SITES] [FIRST_SEED] [--single | --detail | --truth [MAX [MIN [STOP]]]] [--samples N]
//     [--max-fine-samples N] [--and-base]:
// volchange align on generated repetitive sites (tests/registration_clouds/repetitive_site.h), one row per
// site and the issue-18 summary: accepted within 2 cm / 0.01 deg, accepted off by more than 5 cm, refused
// (ambiguity named, truth among the named), and the error within 3 reported standard deviations. --single:
// the ablation, one global search and its best motion taken, no precision check (align before issue 18).
// --detail: also each motion's error in its reported standard deviations, and the fine fit started from the
// truth on the true change mask (what the formulation leaves without search or detector); --truth: that fit
// alone, its planes over a fixed MAX voxel centroids when given, or with MIN grown from MIN to MAX centroids,
// stopped at STOP sd (the ablation behind RobustPointToPlaneIcp::Options::plane_neighbours,
// min_plane_neighbours, plane_stop_sigmas); --samples N: the fine fit's samples per date, --detail's fit from the
// truth's too (default 40000; the ablation of how much of the stable space it measures: all of a site's points
// at 0.35 m, rather than one in about four); --max-fine-samples N: AlignmentOptions::max_fine_samples (0: no
// denser refit where the rotation is the weak link); --and-base: each site so refitted aligned again without it,
// both summaries printed (median error, sd, error / sd, CPU a site).
// Measured (tuning 2001-2006, 40000 -> 160000): rotation error 0.0010 / 0.0036 / 0.0017 / 0.0077 / 0.0059 /
// 0.0034 -> 0.0011 / 0.0024 / 0.0021 / 0.0045 / 0.0045 / 0.0012 deg (median 0.0035 -> 0.0023), translation
// median 1.5 -> 0.75 mm, sd yaw median 0.0087 -> 0.0064 deg, max error / sd 0.74 / 0.50 / 0.70 / 2.89 / 2.58 /
// 0.99 -> 0.98 / 0.61 / 0.97 / 1.23 / 2.04 / 0.75 (median 0.87 -> 0.98), 6 of 6 within 3 sd either way (80000
// on 2001: 0.0012 deg, sd yaw 0.0059, 0.93); held-out 1020 (0.0104 deg, sd yaw 0.0060
// at 40000, the last stop's run) 0.0060 deg, 2.9 mm, sd yaw 0.0082, 1.12 sd (--detail: from the truth on the true
// mask its yaw error is 0.0096 deg at 40000, 0.0049 at 160000: 1020's yaw is the fine fit's sampling of the stable
// space, not the mask nor the search; its yaw widening 3.3 -> 6.6, so the sd grows); held-out 1036 (accepted at
// 40000, 3.6 sd in z) refused: the jackknife's spread in x 36.3 times the clustered sd (at most 30), which more
// samples shrink while the sectors' disagreement stays; about 1.5-2 times the CPU a site. Not made the default this
// stop: 1036's refusal (the inflation cap meets the smaller clustered sd) and the 500k pair's 30 s bar come first.
// The denser refit where the rotation is the weak link (AlignmentOptions::max_fine_samples, on by default (160000);
// `--repetitive 3 2001 --max-fine-samples 160000 --and-base`, `2 2026 ...`, two niced lanes under load 13-31, each site's base run right after
// it; the lanes were stopped there for time): the rule fired on all 5 tuning sites (lever 1.69-2.83, 115k-160k
// samples); rotation error 0.0010 / 0.0036 / 0.0018 / 0.0071 / 0.0029 -> 0.0011 / 0.0023 / 0.0021 / 0.0048 /
// 0.0023 deg (2001-2003, 2026, 2027; median 0.0029 -> 0.0023), translation median 0.9 -> 0.8 mm (2026 4.0 ->
// 2.6), sd yaw median 0.0085 -> 0.0085 (the check's floor carried), max error / sd median 0.78 -> 1.03 (largest
// 2.07 -> 2.33), 5 of 5 within 3 sd either way, no refusal; CPU a site 41.0 / 23.6 / 41.5 / 26.5 / 56.9 -> 43.8 /
// 26.2 / 44.8 / 30.3 / 57.5 s (+0.6 to +3.8). Held-out 1020 (once): 0.0105 deg (last stop) -> 0.0057 deg, 2.7 mm,
// sd yaw 0.0058, 1.63 sd, 141k samples (lever 1.88), within the bar; 1036 (once) accepted, 2.8 mm / 0.0067 deg,
// 3.56 sd (3.33 at the base count, last stop), not refused as when the check ran at 160000. The 500k demolition
// pair (`bench_alignment 500000 --no-anchors [--max-fine-samples 0]`, load 22-31 then 4-22): the rule fires
// there too (lever 2.6-2.8): 37.4-38.0 s CPU against 28.8-29.5 without under that load; idle on 2 cores (lead,
// merged tree) 17.7-18.7 s wall / 28.8-31.0 s CPU against 14.7-15.9 / 23.8-26.2, errors 0.5-1.1 mm against
// 2.1-2.5: under the 30 s on 2 cores, so it is the default.
// Held-out seeds 1001-1050 (`--repetitive 50 1001`, load 15-27):
// planes over a fixed 12 centroids (before) 46 accepted, 4 refused, 0 off by more than 5 cm, max 10.6 mm /
// 0.0145 deg, 35 within 2 cm and 0.01 deg, 44/46 within 3 sd; over a fixed 6: 48 accepted, 2 refused, 0 off,
// max 5.5 mm / 0.0080 deg, 48 within 2 cm and 0.01 deg, 45/48 within 3 sd (seeds 1010, 1033, 1043 at 3.6-4.6
// sd), 31 s CPU a site on average. Planes grown from 6 to 12 while the next centroid lies within 3 sd (the
// default now), on the 11 held-out seeds measured so far (1004, 1007, 1014, 1017, 1019, 1026, 1027, 1028,
// 1033, 1038, 1047: 6 of the 11 that fixed 12 left over 0.01 deg and its 4 refusals; without the round-limit
// refusal, which came after): 10 accepted, 1 refused (1027, degenerate, as before), max 3.9 mm / 0.0095 deg,
// all 10 within 2 cm and 0.01 deg, 9/10 within 3 sd (1033 at 5.6 sd); fixed 12 on the same seeds: 7
// accepted, 4 refused, max 10.6 mm / 0.0145 deg, 2 within 2 cm and 0.01 deg, 7/7 within 3 sd.
// The change mask's own uncertainty added to the sds (the changed space grown by a cell; transform.json
// precision_check.mask), measured one site at a time under load 20-35: held-out 1010 4.26 -> 3.13 sd (y
// left, 3.2 sd from the truth on the true mask too), 1033 5.57 -> 1.76 (roll), 1036 3.85 -> 3.60 (z:
// growing the mask explains 1.3 sd of it), 1001 1.98 -> 1.97, 1026 1.59 -> 1.04, 1027 refused (degenerate);
// tuning 2002, 2019, 2037: 1.29 -> 1.26, 1.13 -> 1.11, 2.01 -> 1.53 (max error / sd over the six motions).
// Held-out 1001-1013 and 1026-1040 (28 sites, two niced lanes; the rest not reached): 27 accepted, 1 refused
// (1027), max 3.3 mm / 0.0073 deg, all 27 within 2 cm and 0.01 deg; within 3 sd 24/27 -> 25/27 (92.6%; 1010
// at 3.13, 1036 at 3.60), median max error / sd 1.64 -> 1.31.

namespace volchange::bench {
int runRepetitiveSites(int argc, char** argv);
}
