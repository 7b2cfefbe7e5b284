#pragma once
/// \file
/// The OctoMap octree the change detector works on: every node holds how many points each survey date
/// put inside it, and what the comparison concluded about it.
///
/// Our depths and OctoMap's: OctoMap always has 16 levels, leaves of size resolution. The comparator
/// builds the tree with resolution = its sub-voxel size and maps the bounding cube of both clouds onto
/// the OctoMap node that starts at key 32768 (OctoMap coordinate 0) at OctoMap depth 16 - F, where F is
/// the comparator's sub-voxel depth. Our depth d is therefore OctoMap depth 16 - F + d, and OctoMap
/// coordinates are the clouds' local coordinates minus the cube's minimum corner (ChangeOcTree::origin()).
/// A .ot file written from it opens in octovis / OctoMap's AbstractOcTree::read() as "ChangeOcTree".

#include <octomap/OcTreeBase.h>
#include <octomap/OcTreeDataNode.h>

#include <cstddef>
#include <cstdint>
#include <iosfwd>

namespace volchange {

/// What a node knows: points of each date inside its cube, and the comparator's verdict.
struct ChangeNodeData {
  enum State : std::uint8_t { NotExamined = 0, Unchanged = 1, Changed = 2 };
  std::uint32_t reference_points = 0;
  std::uint32_t target_points = 0;
  float score = 0.0f;  ///< change score D (1/m^6) when examined
  State state = NotExamined;

  bool operator==(const ChangeNodeData& o) const {
    return reference_points == o.reference_points && target_points == o.target_points && score == o.score &&
           state == o.state;
  }
};

class ChangeOcTreeNode : public octomap::OcTreeDataNode<ChangeNodeData> {
 public:
  /// Field by field, so that no padding byte reaches a file (the files are then byte-identical run to run).
  std::istream& readData(std::istream& s);
  std::ostream& writeData(std::ostream& s) const;
  /// Child \p i, which must not exist yet, created as ChangeOcTree::createNodeChild() does but not counted
  /// in the tree's size: disjoint subtrees can then be built on several threads, and counted after
  /// (ChangeOcTree::countNodes()).
  ChangeOcTreeNode* createUncountedChild(unsigned i);
};

class ChangeOcTree : public octomap::OcTreeBase<ChangeOcTreeNode> {
 public:
  explicit ChangeOcTree(double resolution);
  ChangeOcTree* create() const override { return new ChangeOcTree(resolution); }
  std::string getTreeType() const override { return "ChangeOcTree"; }

  /// The root, created when the tree is empty.
  ChangeOcTreeNode* ensureRoot();
  /// Adds \p created nodes, made by ChangeOcTreeNode::createUncountedChild(), to size().
  void countNodes(std::size_t created);

 private:
  /// Registers the type with OctoMap's factory once, so that AbstractOcTree::read() can rebuild it.
  class StaticMemberInitializer {
   public:
    StaticMemberInitializer();
    void ensureLinking() {}
  };
  static StaticMemberInitializer change_octree_member_init_;
};

}  // namespace volchange
