#include <volchange/filters/change_octree.h>

#include <istream>
#include <ostream>

namespace volchange {

namespace {
template <typename T>
void put(std::ostream& s, const T& v) {
  s.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <typename T>
void get(std::istream& s, T& v) {
  s.read(reinterpret_cast<char*>(&v), sizeof v);
}
}  // namespace

std::istream& ChangeOcTreeNode::readData(std::istream& s) {
  get(s, value.reference_points);
  get(s, value.target_points);
  get(s, value.score);
  std::uint8_t state = 0;
  get(s, state);
  value.state = state <= ChangeNodeData::Changed ? static_cast<ChangeNodeData::State>(state)
                                                 : ChangeNodeData::NotExamined;
  return s;
}

std::ostream& ChangeOcTreeNode::writeData(std::ostream& s) const {
  put(s, value.reference_points);
  put(s, value.target_points);
  put(s, value.score);
  put(s, static_cast<std::uint8_t>(value.state));
  return s;
}

ChangeOcTreeNode* ChangeOcTreeNode::createUncountedChild(unsigned i) {
  // As OcTreeBaseImpl::allocNodeChildren() and createNodeChild(), whose deleteNodeRecurs() frees them.
  if (!children) {
    children = new octomap::AbstractOcTreeNode*[8];
    for (unsigned c = 0; c < 8; ++c) children[c] = nullptr;
  }
  auto* child = new ChangeOcTreeNode();
  children[i] = child;
  return child;
}

void ChangeOcTree::countNodes(std::size_t created) {
  tree_size += created;
  size_changed = true;
}

ChangeOcTree::ChangeOcTree(double resolution) : octomap::OcTreeBase<ChangeOcTreeNode>(resolution) {
  change_octree_member_init_.ensureLinking();
}

ChangeOcTreeNode* ChangeOcTree::ensureRoot() {
  if (!root) {
    root = new ChangeOcTreeNode();
    ++tree_size;
  }
  return root;
}

ChangeOcTree::StaticMemberInitializer::StaticMemberInitializer() {
  ChangeOcTree* prototype = new ChangeOcTree(0.1);
  prototype->clearKeyRays();
  octomap::AbstractOcTree::registerTreeType(prototype);
}

ChangeOcTree::StaticMemberInitializer ChangeOcTree::change_octree_member_init_;

}  // namespace volchange
