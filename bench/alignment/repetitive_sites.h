#pragma once
// bench_alignment --repetitive [SITES] [FIRST_SEED] [--single | --detail | --truth [NEIGHBOURS]]: volchange align on generated repetitive
// sites (tests/registration_clouds/repetitive_site.h), one row per site and the issue-18 summary: accepted
// within 2 cm / 0.01 deg, accepted off by more than 5 cm, refused (ambiguity named, truth among the named),
// and the error within 3 reported standard deviations. --single: the ablation, one global search and its
// best motion taken, no precision check (align before issue 18). --detail: also each motion's error in
// its reported standard deviations, and the fine fit started from the truth on the true change mask (what
// the formulation leaves without search or detector); --truth: that fit alone, its planes over NEIGHBOURS
// voxel centroids when given (the ablation behind RobustPointToPlaneIcp::Options::plane_neighbours).

namespace volchange::bench {
int runRepetitiveSites(int argc, char** argv);
}
