// The change detector's octree is an OctoMap octree (volchange::ChangeOcTree): walk it with OctoMap's
// iterators, write it as a .ot file (octovis opens it) and read it back through OctoMap's factory.
//
//   octomap_change_tree [out.ot]     a generated pair: a 6 x 4 x 2 m heap added on a 30 x 30 m site

#include <volchange/filters/change_octree.h>
#include <volchange/filters/hierarchical_octree_comparator.h>

#include <octomap/AbstractOcTree.h>

#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <random>
#include <string>

namespace {

volchange::PointCloud ground(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 30.0f);
  volchange::PointCloud c;
  for (int i = 0; i < 60000; ++i) c.points.emplace_back(u(rng), u(rng), 0.0f);
  return c;
}

}  // namespace

int main(int argc, char** argv) try {
  const std::string path = argc > 1 ? argv[1] : "change_tree.ot";
  const volchange::PointCloud before = ground(1);
  volchange::PointCloud after = ground(2);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> x(12.0f, 18.0f), y(13.0f, 17.0f), z(0.0f, 2.0f);
  for (int i = 0; i < 8000; ++i) after.points.emplace_back(x(rng), y(rng), 2.0f);  // the heap's top
  for (int i = 0; i < 3000; ++i) {                                                  // and its sides
    after.points.emplace_back(12.0f, y(rng), z(rng));
    after.points.emplace_back(18.0f, y(rng), z(rng));
  }

  volchange::HierarchicalOctreeComparator comparator;
  comparator.setReferenceCloud(before);
  comparator.setTargetCloud(after);
  const volchange::HierarchicalOctreeComparator::Summary summary = comparator.compute();
  std::printf("%s\n", summary.BriefReport().c_str());

  // OctoMap's tree iterator: per OctoMap depth, the nodes, those the comparison found changed, and the
  // target points inside those.
  const volchange::ChangeOcTree& tree = *comparator.octree();
  struct Counts {
    std::size_t nodes = 0, changed = 0, target_points = 0;
  };
  std::map<unsigned, Counts> per_depth;
  for (auto it = tree.begin_tree(), end = tree.end_tree(); it != end; ++it) {
    const volchange::ChangeNodeData& d = it->getValue();
    Counts& c = per_depth[it.getDepth()];
    ++c.nodes;
    if (d.state != volchange::ChangeNodeData::Changed) continue;
    ++c.changed;
    c.target_points += d.target_points;
  }
  for (const auto& [depth, c] : per_depth)
    if (c.changed)
      std::printf("octomap depth %2u: %zu nodes, %zu changed holding %zu target points\n", depth, c.nodes, c.changed,
                  c.target_points);

  // The .ot file, read back as any OctoMap tree is.
  comparator.writeOctoMap(path);
  std::unique_ptr<octomap::AbstractOcTree> read(octomap::AbstractOcTree::read(path));
  const auto* back = dynamic_cast<const volchange::ChangeOcTree*>(read.get());
  if (!back) throw std::runtime_error(path + ": not read back as a ChangeOcTree");
  std::printf("%s: %s, %zu nodes (written %zu), resolution %.4f m\n", path.c_str(), back->getTreeType().c_str(),
              back->size(), tree.size(), back->getResolution());
  return back->size() == tree.size() && summary.target_changed > 0 ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "octomap_change_tree: %s\n", e.what());
  return 1;
}
