#pragma once
// bench_alignment --repetitive [SITES] [FIRST_SEED] [--single]: volchange align on generated repetitive
// sites (tests/registration_clouds/repetitive_site.h), one row per site and the issue-18 summary: accepted
// within 2 cm / 0.01 deg, accepted off by more than 5 cm, refused (ambiguity named, truth among the named),
// and the error within 3 reported standard deviations. --single: the ablation, one global search and its
// best motion taken, no precision check (align before issue 18).

namespace volchange::bench {
int runRepetitiveSites(int argc, char** argv);
}
