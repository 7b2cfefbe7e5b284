// bench_detection: volchange's HierarchicalOctreeComparator against the anchors on the same data in the
// same run.
//  Accuracy, on every consecutive pair of the synthetic demolition series (default scene options), per
//  point over both clouds: PCL's OctreePointCloudChangeDetector both ways at its best leaf size, and
//  cloud-to-cloud nearest-neighbour distance (KdTreeFLANN, both ways) at its best threshold; both
//  sweeps pick the best F1 per pair, the most favourable setting for the anchors.
//  Speed: the whole `volchange detect` process (reading, detecting, volumes, writing) on a pair of
//  --points points per cloud against PCL's change detector both ways at a 0.25 m leaf in memory on the
//  same clouds, --repeat rounds alternating the two, medians compared; the process's peak memory
//  (getrusage of the child); then the same at --large points.

#include <volchange/common/cloud_io.h>
#include <volchange/filters/change_accuracy.h>
#include <volchange/filters/hierarchical_octree_comparator.h>
#include <volchange/scene/demolition_scene.h>

#include "anchors.h"

#include "command_line.h"

#include <boost/program_options.hpp>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <vector>

extern char** environ;

using namespace volchange;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Run {
  double seconds = 0.0;
  double cpu_seconds = 0.0;  ///< user + system of the process: what a loaded machine does not inflate
  long peak_kb = 0;
  int exit_code = -1;
};

/// Runs a program, returning its wall time and its own peak resident memory.
Run runProcess(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  Run run;
  const auto t0 = Clock::now();
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return run;
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  run.seconds = since(t0);
  run.peak_kb = usage.ru_maxrss;
  run.cpu_seconds = usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

void accuracyTable(int threads) {
  scene::SceneOptions options;
  const scene::Series series = scene::generateDemolitionSeries(options);
  std::printf("\nAccuracy on the synthetic demolition series (default scene options), per point over both clouds\n");
  std::printf("%-6s %-34s %9s %9s %9s %10s\n", "pair", "method", "precision", "recall", "F1", "parameter");
  bool volchange_wins = true;
  for (const scene::IntervalTruth& truth : series.intervals) {
    const PointCloud& ref = series.dates[static_cast<std::size_t>(truth.from)].cloud;
    const PointCloud& tgt = series.dates[static_cast<std::size_t>(truth.to)].cloud;
    const std::string pair = std::to_string(truth.from) + "->" + std::to_string(truth.to);

    HierarchicalOctreeComparator comparator;
    HierarchicalOctreeComparator::Options o;
    o.threads = threads;
    comparator.setOptions(o);
    comparator.setReferenceCloud(ref);
    comparator.setTargetCloud(tgt);
    const auto t0 = Clock::now();
    const auto summary = comparator.compute();
    const double seconds = since(t0);
    ChangeAccuracy ours;
    ours.add(comparator.referenceChanged(), truth.reference_changed);
    ours.add(comparator.targetChanged(), truth.target_changed);

    const bench::PairAnchors anchors(ref, tgt);
    const bench::PairTruth labels{truth.reference_changed, truth.target_changed};
    const bench::Best octree = bench::bestOctree(anchors, labels, {0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.75, 1.0, 1.5});
    std::vector<double> thresholds;
    for (double t = 0.04; t <= 1.0; t += 0.02) thresholds.push_back(t);
    const bench::Best c2c = bench::bestNearest(anchors, labels, thresholds);
    const auto row = [&](const char* method, const ChangeAccuracy& a, const std::string& parameter) {
      std::printf("%-6s %-34s %9.4f %9.4f %9.4f %10s\n", pair.c_str(), method, a.precision(), a.recall(), a.f1(),
                  parameter.c_str());
    };
    char leaf_text[32], threshold_text[32];
    std::snprintf(leaf_text, sizeof leaf_text, "%.2f m", octree.parameter);
    std::snprintf(threshold_text, sizeof threshold_text, "%.2f m", c2c.parameter);
    row("volchange (defaults)", ours, "-");
    row("PCL octree change detector x2", octree.accuracy, leaf_text);
    row("C2C nearest distance x2", c2c.accuracy, threshold_text);
    std::printf("%-6s   %zu + %zu points, volchange %.2f s; %s\n", pair.c_str(), ref.size(), tgt.size(), seconds,
                summary.BriefReport().c_str());
    volchange_wins = volchange_wins && ours.f1() > octree.accuracy.f1() && ours.f1() > c2c.accuracy.f1();
  }
  std::printf("volchange's F1 beats both anchors on every pair: %s\n", volchange_wins ? "yes" : "NO");
}

/// Times of one side over the repetitions; the median is what the ratios use (one slow run, a page
/// cache miss or another job's burst, moves neither side).
struct Timings {
  std::vector<double> seconds, cpu_seconds;
  double median() const { return medianOf(seconds); }
  double best() const { return seconds.empty() ? 0.0 : *std::min_element(seconds.begin(), seconds.end()); }
  double medianCpu() const { return medianOf(cpu_seconds); }
  std::string list() const {
    std::string out;
    char t[32];
    for (double s : seconds) std::snprintf(t, sizeof t, "%s%.3f", out.empty() ? "" : " ", s), out += t;
    return out;
  }

 private:
  static double medianOf(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  }
};

struct SpeedResult {
  Timings detect, pcl;
  long peak_kb = 0;
  bool all_exited_zero = true;
};

double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

/// The pair is generated and written once; then \p repeat rounds, each one `volchange detect` process and
/// (with_pcl) one PCL run, alternating, so that both sides see the same machine state.
SpeedResult speed(std::size_t points, bool with_pcl, const std::string& work, int threads, int repeat) {
  scene::SceneOptions options;
  const scene::Series pair = scene::generateDemolitionPair(options, points);
  const std::string dir = work + "/pair_" + std::to_string(points);
  std::filesystem::create_directories(dir);
  writeCloud(dir + "/reference.ply", pair.dates[0].cloud);
  writeCloud(dir + "/target.ply", pair.dates[1].cloud);
  bench::PclCloud::Ptr a, b;
  if (with_pcl) a = bench::toPcl(pair.dates[0].cloud), b = bench::toPcl(pair.dates[1].cloud);
  SpeedResult r;
  for (int round = 0; round < repeat; ++round) {
    const Run detect = runProcess({std::string(VOLCHANGE_BINARY_DIR) + "/bin/volchange", "detect", dir + "/reference.ply",
                                   dir + "/target.ply", "-o", dir + "/out", "--quiet", "--threads", std::to_string(threads)});
    r.detect.seconds.push_back(detect.seconds);
    r.detect.cpu_seconds.push_back(detect.cpu_seconds);
    r.peak_kb = std::max(r.peak_kb, detect.peak_kb);
    r.all_exited_zero = r.all_exited_zero && detect.exit_code == 0;
    if (with_pcl) {
      const auto t0 = Clock::now();
      const double cpu0 = threadCpuSeconds();
      const auto added = bench::pclNewPoints(a, b, 0.25);
      const auto removed = bench::pclNewPoints(b, a, 0.25);
      r.pcl.seconds.push_back(since(t0));
      r.pcl.cpu_seconds.push_back(threadCpuSeconds() - cpu0);
    }
  }
  std::printf("%zu + %zu points, %d rounds: volchange detect process %s s (median %.3f, best %.3f, cpu %.3f; peak %.1f MB%s)\n",
              pair.dates[0].cloud.size(), pair.dates[1].cloud.size(), repeat, r.detect.list().c_str(),
              r.detect.median(), r.detect.best(), r.detect.medianCpu(), r.peak_kb / 1024.0,
              r.all_exited_zero ? "" : "; A RUN FAILED");
  if (with_pcl)
    std::printf("  PCL change detector both ways, 0.25 m, in memory %s s (median %.3f, best %.3f, cpu %.3f)\n",
                r.pcl.list().c_str(), r.pcl.median(), r.pcl.best(), r.pcl.medianCpu());
  std::filesystem::remove_all(dir);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  namespace po = boost::program_options;
  std::size_t points = 500000, large = 5000000, huge = 0;
  int threads = 0, repeat = 3;
  std::string work = (std::filesystem::temp_directory_path() / "bench_detection").string();
  po::options_description desc("bench_detection options");
  desc.add_options()("help,h", "this help")
    ("points", po::value(&points)->default_value(points), "points per cloud of the speed pair")
    ("large", po::value(&large)->default_value(large), "points per cloud of the scaling pair (0: skip)")
    ("huge", po::value(&huge)->default_value(huge), "points per cloud of a memory run, e.g. 20000000 (0: skip)")
    ("threads", po::value(&threads)->default_value(threads), "threads for volchange (0: all cores)")
    ("repeat", po::value(&repeat)->default_value(repeat), "timed rounds of each speed run (medians are compared)")
    ("work", po::value(&work)->default_value(work), "scratch folder")
    ("skip-accuracy", "skip the accuracy table")("skip-speed", "skip the speed runs");
  po::variables_map vm;
  if (!bench::parseCommandLine(argc, argv, desc, vm)) return 0;
  bool ok = true;
  if (!vm.count("skip-accuracy")) accuracyTable(threads);
  if (!vm.count("skip-speed")) {
    std::printf("\nSpeed (the whole `volchange detect` process, with I/O, vs PCL's detector in memory)\n");
    if (repeat < 1) throw po::error("--repeat must be at least 1");
    const SpeedResult base = speed(points, true, work, threads, repeat);
    const double ratio = base.detect.median() / base.pcl.median();
    // Best of the rounds too: each side's least disturbed run (another job on the other core slows a run by
    // up to 2x on this kind of machine, and either side can catch it).
    const double best_ratio = base.detect.best() / base.pcl.best();
    std::printf("ratio volchange / PCL = %.3f (medians), %.3f (bests); must be <= 1: %s; peak memory %.1f MB (must be < 1024): %s\n",
                ratio, best_ratio, ratio <= 1.0 && best_ratio <= 1.0 ? "ok" : "NO", base.peak_kb / 1024.0,
                base.peak_kb < 1024 * 1024 ? "ok" : "NO");
    // Wall time is the target; on a machine other jobs load, CPU time says how much work each side did.
    std::printf("cpu-time ratio volchange / PCL = %.3f (volchange uses all cores: wall < cpu when they are free)\n",
                base.detect.medianCpu() / base.pcl.medianCpu());
    ok = ok && ratio <= 1.0 && best_ratio <= 1.0 && base.all_exited_zero;
    if (large > 0) {
      const SpeedResult big = speed(large, false, work, threads, repeat);
      const double scaling = big.detect.median() / base.detect.median();
      const double best_scaling = big.detect.best() / base.detect.best();
      std::printf("%zu vs %zu points: %.2fx the time (medians), %.2fx (bests); must be <= 12: %s; %.2fx the cpu time\n",
                  large, points, scaling, best_scaling, scaling <= 12.0 && best_scaling <= 12.0 ? "ok" : "NO",
                  big.detect.medianCpu() / base.detect.medianCpu());
      ok = ok && scaling <= 12.0 && best_scaling <= 12.0 && big.all_exited_zero;
    }
    if (huge > 0) {
      const SpeedResult h = speed(huge, false, work, threads, 1);
      std::printf("%zu points: peak %.2f GB (must be < 24): %s\n", huge, h.peak_kb / 1048576.0,
                  h.all_exited_zero && h.peak_kb < 24L * 1048576 ? "ok" : "NO");
    }
  }
  return ok ? 0 : 1;
}
