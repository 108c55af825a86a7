// URDF -> ChainModel<7>. Init-time only: allocates, parses and validates, then hands back a model
// that the real-time algorithms use unchanged. Every rejection names the file and the element.
#include "bimanual/control/urdf/urdf_loader.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "bimanual/control/model/inertia.hpp"

namespace bimanual::urdf {
namespace {

using model::ArmModel;
using model::BodyInertia;

// A validation failure, without the source name; the API boundary throws it as a
// std::runtime_error that starts with the source name.
struct LoadError {
  std::string message;
};

// urdfdom reports parse problems through console_bridge; capture them for our error text instead
// of letting them go to stderr unattributed.
class CaptureLog : public console_bridge::OutputHandler {
 public:
  CaptureLog() { console_bridge::useOutputHandler(this); }
  ~CaptureLog() override { console_bridge::restorePreviousOutputHandler(); }
  CaptureLog(const CaptureLog&) = delete;
  CaptureLog& operator=(const CaptureLog&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_WARN) return;
    if (!text_.empty()) text_ += "; ";
    text_ += text;
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

bool finite(double x) { return std::isfinite(x); }
bool finite(const ::urdf::Vector3& v) { return finite(v.x) && finite(v.y) && finite(v.z); }

std::string fmt(double x) {
  std::ostringstream os;
  os.precision(6);
  os << x;
  return os.str();
}

SE3 toSE3(const ::urdf::Pose& pose, const std::string& what) {
  const auto& r = pose.rotation;
  if (!finite(pose.position) || !finite(r.x) || !finite(r.y) || !finite(r.z) || !finite(r.w)) {
    throw LoadError{what + ": origin is not finite"};
  }
  SE3 X;
  X.R = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
  X.p = Vector3(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

// Mass properties of a link in its own frame. A non-positive mass or a non-positive-definite
// inertia is refused (the dynamics would be meaningless); a violated triangle inequality is a real
// defect of some upstream data (franka_description's FER link 4) and only earns a warning: the
// controller's model uses it as given (docs/robots.md).
BodyInertia linkInertia(const ::urdf::Link& link, std::vector<std::string>& warnings) {
  const std::string where = "link '" + link.name + "' <inertial>";
  const ::urdf::Inertial& in = *link.inertial;
  if (!finite(in.mass) || in.mass <= 0.0) {
    throw LoadError{where + ": mass must be positive (got " + fmt(in.mass) + " kg)"};
  }
  Matrix3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!I.allFinite()) throw LoadError{where + ": inertia is not finite"};
  const Vector3 m = model::principalMoments(I);
  if (!(m(0) > 0.0)) {
    throw LoadError{where + ": inertia is not positive definite (principal moments " + fmt(m(0)) +
                    ", " + fmt(m(1)) + ", " + fmt(m(2)) + ")"};
  }
  if (!model::satisfiesTriangleInequality(m)) {
    warnings.push_back(where + ": inertia violates the triangle inequality (principal moments " +
                       fmt(m(0)) + " + " + fmt(m(1)) + " < " + fmt(m(2)) +
                       "): no rigid body has it; the model uses it as given, the simulation "
                       "refuses it unless sim.yaml asks for arm_inertia: nearest_consistent");
  }
  const SE3 X_link_com = toSE3(in.origin, where);
  BodyInertia b;
  b.mass = in.mass;
  b.com = X_link_com.p;
  b.I_com = X_link_com.R * I * X_link_com.R.transpose();
  return b;
}

// Adds `extra` (given in a frame at X_body_extra) to `body` (in the body frame).
void mergeInertia(BodyInertia& body, const BodyInertia& extra, const SE3& X_body_extra) {
  const double m0 = body.mass;
  const double m1 = extra.mass;
  const Vector3 c1 = X_body_extra * extra.com;
  const Matrix3 I1 = X_body_extra.R * extra.I_com * X_body_extra.R.transpose();
  const double m = m0 + m1;
  const Vector3 c = (m0 * body.com + m1 * c1) / m;
  auto shift = [](double mass, const Vector3& d) {
    return Matrix3(mass * (d.squaredNorm() * Matrix3::Identity() - d * d.transpose()));
  };
  body.I_com = body.I_com + shift(m0, body.com - c) + I1 + shift(m1, c1 - c);
  body.com = c;
  body.mass = m;
}

std::string jointTypeName(int type) {
  switch (type) {
    case ::urdf::Joint::REVOLUTE:
      return "revolute";
    case ::urdf::Joint::CONTINUOUS:
      return "continuous";
    case ::urdf::Joint::PRISMATIC:
      return "prismatic";
    case ::urdf::Joint::FLOATING:
      return "floating";
    case ::urdf::Joint::PLANAR:
      return "planar";
    case ::urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

std::string childNames(const ::urdf::Link& link) {
  std::string s;
  for (const auto& c : link.child_links) s += (s.empty() ? "'" : ", '") + c->name + "'";
  return s;
}

// Links from base to tip (both included). Without a tip, the chain runs down from the base as
// long as it does not branch.
std::vector<const ::urdf::Link*> findChain(const ::urdf::ModelInterface& urdf,
                                           const ChainSpec& spec) {
  const std::string base_name = spec.base_link.empty() ? urdf.getRoot()->name : spec.base_link;
  const auto base = urdf.getLink(base_name);
  if (!base) throw LoadError{"base link '" + base_name + "' not found"};

  const ::urdf::Link* tip = nullptr;
  if (spec.tip_link.empty()) {
    tip = base.get();
    while (!tip->child_links.empty()) {
      if (tip->child_links.size() > 1) {
        throw LoadError{"link '" + tip->name + "' branches (children " + childNames(*tip) +
                        "): name the tip link the chain ends at (robot.hand_frame, or --tip)"};
      }
      tip = tip->child_links.front().get();
    }
  } else {
    const auto t = urdf.getLink(spec.tip_link);
    if (!t) throw LoadError{"tip link '" + spec.tip_link + "' not found"};
    tip = t.get();
  }

  std::vector<const ::urdf::Link*> chain;
  for (const ::urdf::Link* l = tip; l != nullptr; l = l->getParent().get()) {
    chain.push_back(l);
    if (l == base.get()) break;
  }
  std::reverse(chain.begin(), chain.end());
  if (chain.front() != base.get()) {
    throw LoadError{"tip link '" + tip->name + "' is not below base link '" + base_name +
                    "': name a base that is an ancestor of the tip (robot.base_link, or --base)"};
  }
  return chain;
}

Vector3 unitAxis(const ::urdf::Joint& joint) {
  const Vector3 a(joint.axis.x, joint.axis.y, joint.axis.z);
  if (!a.allFinite() || std::abs(a.norm() - 1.0) > 1e-6) {
    throw LoadError{"joint '" + joint.name + "': <axis> must be a unit vector (got " + fmt(a.x()) +
                    " " + fmt(a.y()) + " " + fmt(a.z()) + ")"};
  }
  return a.normalized();
}

void checkRevolute(const ::urdf::Joint& joint, Vector3& axis_out) {
  const std::string where = "joint '" + joint.name + "'";
  if (!joint.limits) throw LoadError{where + ": missing <limit>"};
  const auto& lim = *joint.limits;
  if (!finite(lim.lower) || !finite(lim.upper) || !(lim.lower < lim.upper)) {
    throw LoadError{where + ": <limit> needs lower < upper (got lower=" + fmt(lim.lower) +
                    ", upper=" + fmt(lim.upper) + ")"};
  }
  if (!finite(lim.effort) || lim.effort <= 0.0) {
    throw LoadError{where + ": <limit effort> must be positive (got " + fmt(lim.effort) + ")"};
  }
  if (!finite(lim.velocity) || lim.velocity <= 0.0) {
    throw LoadError{where + ": <limit velocity> must be positive (got " + fmt(lim.velocity) + ")"};
  }
  axis_out = unitAxis(joint);
}

// A joint on the chain must be revolute with limits, or fixed, and independent.
void checkChainJoint(const ::urdf::Joint& j) {
  if (j.mimic) {
    throw LoadError{"joint '" + j.name + "' on the chain mimics '" + j.mimic->joint_name +
                    "': the model's joints are independent (make it revolute without <mimic>, or "
                    "end the chain before it)"};
  }
  if (j.type == ::urdf::Joint::CONTINUOUS) {
    throw LoadError{"joint '" + j.name +
                    "' has type continuous: the model needs position limits (make it revolute "
                    "with <limit lower upper effort velocity>)"};
  }
  if (j.type != ::urdf::Joint::REVOLUTE && j.type != ::urdf::Joint::FIXED) {
    throw LoadError{"joint '" + j.name + "' has type " + jointTypeName(j.type) +
                    ": only revolute (with limits) and fixed joints are supported on the chain"};
  }
}

// A joint's <origin>: its frame in its parent link's frame.
SE3 jointOrigin(const ::urdf::Joint& joint) {
  return toSE3(joint.parent_to_joint_origin_transform, "joint '" + joint.name + "' <origin>");
}

// The pose a joint's motion adds at position `q` (rad or m) along its unit axis.
SE3 jointMotion(const ::urdf::Joint& joint, double q) {
  SE3 X;
  const Vector3 a = unitAxis(joint);
  if (joint.type == ::urdf::Joint::PRISMATIC) {
    X.p = q * a;
  } else {
    X.R = Eigen::AngleAxisd(q, a).toRotationMatrix();
  }
  return X;
}

// A moving side-branch joint without a held position: what to configure.
LoadError unheld(const ::urdf::Joint& joint, const std::string& parent, const std::string& master) {
  return {"joint '" + joint.name + "' (" + jointTypeName(joint.type) + ", below link '" + parent +
          "') moves a side branch off the chain: hold it at a position (robot.lumped_joints: {" +
          master + ": VALUE} in the system configuration, --lumped " + master +
          "=VALUE for bimanual_model) to lump its links into the arm, or end the chain above "
          "link '" +
          parent + "' (below the tip is not part of the model)"};
}

// Builds the fixed-size model from the tree: the chain's bodies, with every side branch hanging
// off a moving body (not below the tip) lumped into it (fixed joints as they are, moving ones held
// where the spec says) and every link rigidly attached to a body kept as an operational frame.
class Builder {
 public:
  Builder(const ::urdf::ModelInterface& urdf, const ChainSpec& spec, LoadNotes* notes)
      : urdf_(urdf), spec_(spec), notes_(notes) {}

  ArmModel build(const std::string& source) {
    const auto chain = findChain(urdf_, spec_);
    checkChain(chain);
    checkLumpedJointsExist();
    m_.source = source;
    m_.base_link = chain.front()->name;
    m_.X_W_base = spec_.X_W_base;
    m_.gravity_W = spec_.gravity_W;
    if (!m_.gravity_W.allFinite()) throw LoadError{"gravity is not finite"};
    SE3 X_ref_link;  // the current link in the frame of joint idx_ (or of the base)
    for (std::size_t li = 1; li < chain.size(); ++li) {
      const ::urdf::Link& link = *chain[li];
      X_ref_link = addChainLink(link, X_ref_link);
      if (li + 1 == chain.size() || idx_ < 0) continue;  // below the tip: not the model's
      for (const auto& child : link.child_links) {
        if (child.get() != chain[li + 1]) addBranch(*child, X_ref_link, link.name);
      }
    }
    for (const auto& lj : spec_.lumped_joints) {
      if (used_.count(lj.name) == 0) {
        warnings_.push_back("robot.lumped_joints holds joint '" + lj.name +
                            "', which moves nothing of the model (it is not below a moving body)");
      }
    }
    if (notes_ != nullptr) {
      for (const auto& w : warnings_) notes_->warnings.push_back(source + ": " + w);
      notes_->collisions += collisions_;
      notes_->collision_meshes += collision_meshes_;
    }
    return m_;
  }

 private:
  void checkChain(const std::vector<const ::urdf::Link*>& chain) {
    int actuated = 0;
    for (std::size_t i = 1; i < chain.size(); ++i) {
      const ::urdf::Joint& j = *chain[i]->parent_joint;
      checkChainJoint(j);
      if (j.type == ::urdf::Joint::REVOLUTE) ++actuated;
      if (lumped(j.name) != nullptr) {
        throw LoadError{"joint '" + j.name +
                        "' is on the chain and cannot be lumped (robot.lumped_joints names joints "
                        "of side branches only)"};
      }
    }
    if (actuated != kN) {
      throw LoadError{"the chain '" + chain.front()->name + "' -> '" + chain.back()->name +
                      "' has " + std::to_string(actuated) + " revolute joints; exactly " +
                      std::to_string(kN) + " are required"};
    }
  }

  void checkLumpedJointsExist() const {
    for (const auto& lj : spec_.lumped_joints) {
      if (!urdf_.getJoint(lj.name)) {
        throw LoadError{"robot.lumped_joints names joint '" + lj.name +
                        "', which is not in the URDF"};
      }
      if (!std::isfinite(lj.position)) {
        throw LoadError{"robot.lumped_joints: the position of '" + lj.name + "' is not finite"};
      }
    }
  }

  // One link of the chain: a new body after a revolute joint, merged into the current body after a
  // fixed one. Returns the link's pose in the current joint frame.
  SE3 addChainLink(const ::urdf::Link& link, const SE3& X_ref_parent) {
    const ::urdf::Joint& joint = *link.parent_joint;
    SE3 X_ref_link = X_ref_parent * jointOrigin(joint);
    const bool moves = joint.type == ::urdf::Joint::REVOLUTE;
    if (moves) {
      ++idx_;
      const auto u = static_cast<std::size_t>(idx_);
      checkRevolute(joint, m_.axis[u]);
      m_.joint_names[u] = joint.name;
      m_.X_parent_joint[u] = X_ref_link;
      m_.q_min[idx_] = joint.limits->lower;
      m_.q_max[idx_] = joint.limits->upper;
      m_.dq_max[idx_] = joint.limits->velocity;
      m_.tau_max[idx_] = joint.limits->effort;
      X_ref_link = SE3::Identity();
    }
    if (idx_ < 0) return X_ref_link;  // before the first joint: part of the fixed base
    addLink(link, X_ref_link, moves && idx_ < kN - 1);
    return X_ref_link;
  }

  // A side branch rooted at `link`, its parent (`parent_name`) at X_ref_parent in the current
  // joint frame: lumped into the current body, link by link.
  void addBranch(const ::urdf::Link& link, const SE3& X_ref_parent,
                 const std::string& parent_name) {
    const ::urdf::Joint& joint = *link.parent_joint;
    SE3 X_ref_link = X_ref_parent * jointOrigin(joint);
    if (joint.type != ::urdf::Joint::FIXED) {
      X_ref_link = X_ref_link * jointMotion(joint, heldPosition(joint, parent_name));
    }
    addLink(link, X_ref_link, false);
    for (const auto& child : link.child_links) addBranch(*child, X_ref_link, link.name);
  }

  // Where a moving side-branch joint is held: the spec's position, or its master's through
  // <mimic>; a warning names it. Refused without one, saying how to configure it.
  double heldPosition(const ::urdf::Joint& joint, const std::string& parent_name) {
    if (joint.type != ::urdf::Joint::REVOLUTE && joint.type != ::urdf::Joint::CONTINUOUS &&
        joint.type != ::urdf::Joint::PRISMATIC) {
      throw LoadError{"joint '" + joint.name + "' (below link '" + parent_name + "') has type " +
                      jointTypeName(joint.type) +
                      ": the model takes revolute, continuous, prismatic and fixed joints"};
    }
    const std::string master = joint.mimic ? joint.mimic->joint_name : joint.name;
    const LumpedJoint* held = lumped(master);
    if (held == nullptr) throw unheld(joint, parent_name, master);
    used_.insert(master);
    double q = held->position;
    if (joint.mimic) q = joint.mimic->multiplier * q + joint.mimic->offset;
    const bool limited = joint.type != ::urdf::Joint::CONTINUOUS && joint.limits;
    if (limited && (q < joint.limits->lower || q > joint.limits->upper)) {
      throw LoadError{"joint '" + joint.name + "' is held at " + fmt(q) + ", outside its limits [" +
                      fmt(joint.limits->lower) + ", " + fmt(joint.limits->upper) +
                      "] (robot.lumped_joints)"};
    }
    const std::string unit = joint.type == ::urdf::Joint::PRISMATIC ? " m" : " rad";
    warnings_.push_back("joint '" + joint.name + "' (" + jointTypeName(joint.type) +
                        ", below link '" + parent_name + "') is held at " + fmt(q) + unit +
                        (joint.mimic ? " (mimics '" + master + "')" : "") +
                        ": its links are lumped into the body of '" +
                        m_.joint_names[static_cast<std::size_t>(idx_)] + "'");
    return q;
  }

  const LumpedJoint* lumped(const std::string& name) const {
    for (const auto& lj : spec_.lumped_joints) {
      if (lj.name == name) return &lj;
    }
    return nullptr;
  }

  // Merges a link's inertia into the current body and keeps the link as an operational frame
  // (unless it is a joint frame itself: `joint_frame`).
  void addLink(const ::urdf::Link& link, const SE3& X_ref_link, bool joint_frame) {
    for (const auto& c : link.collision_array) {
      ++collisions_;
      if (c && c->geometry && c->geometry->type == ::urdf::Geometry::MESH) ++collision_meshes_;
    }
    if (link.inertial) {
      mergeInertia(m_.body[static_cast<std::size_t>(idx_)], linkInertia(link, warnings_),
                   X_ref_link);
    }
    if (joint_frame) return;
    if (m_.num_frames >= model::kMaxFrames) {
      throw LoadError{"link '" + link.name + "': more than " + std::to_string(model::kMaxFrames) +
                      " operational frames (links fixed to the arm's bodies)"};
    }
    model::Frame& f = m_.frames[static_cast<std::size_t>(m_.num_frames++)];
    f.name = link.name;
    f.parent_joint = idx_;
    f.X_joint_frame = X_ref_link;
  }

  static constexpr int kN = hal::kArmJoints;
  const ::urdf::ModelInterface& urdf_;
  const ChainSpec& spec_;
  LoadNotes* notes_;
  ArmModel m_;
  int idx_ = -1;  // the joint whose body the current link belongs to
  std::vector<std::string> warnings_;
  std::set<std::string> used_;  // lumped joints that held a branch
  int collisions_ = 0, collision_meshes_ = 0;
};

// TinyXML 2.6 (urdfdom's parser, and ours below) steps over a UTF-8 sequence by its lead byte's
// length, so a sequence cut short at the end of the text makes it read past the buffer (found by
// fuzz_urdf, ASan: heap-buffer-overflow in TiXmlBase::ReadName). A URDF is refused unless it is
// valid UTF-8 without NUL bytes; throws naming the first bad byte's offset.
void refuseInvalidUtf8(const std::string& xml) {
  const auto* b = reinterpret_cast<const unsigned char*>(xml.data());
  const std::size_t n = xml.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = b[i];
    const std::size_t len = c < 0x80           ? 1
                            : (c >> 5) == 0x6  ? 2
                            : (c >> 4) == 0xE  ? 3
                            : (c >> 3) == 0x1E ? 4
                                               : 0;
    bool ok = c != 0 && len != 0 && i + len <= n;
    for (std::size_t k = 1; ok && k < len; ++k) ok = (b[i + k] & 0xC0) == 0x80;
    if (!ok) {
      throw LoadError{"not valid UTF-8 text (byte " + std::to_string(i) +
                      "): a URDF is an XML file in UTF-8"};
    }
    i += len;
  }
}

// The joints' parent -> child links as the XML states them (TinyXML, the parser urdfdom itself
// uses). urdfdom links a graph with a closed loop into shared_ptr cycles that it never frees (found
// by fuzz_urdf), so a loop is refused here, before urdfdom builds anything. Malformed XML and
// missing attributes are left to urdfdom, which reports them.
void refuseClosedLoops(const std::string& xml) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  const TiXmlElement* robot = doc.Error() ? nullptr : doc.FirstChildElement("robot");
  if (robot == nullptr) return;
  std::map<std::string, std::string> parent_of, joint_of;  // child link -> parent link, joint
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j != nullptr;
       j = j->NextSiblingElement("joint")) {
    const TiXmlElement* p = j->FirstChildElement("parent");
    const TiXmlElement* c = j->FirstChildElement("child");
    const char* name = j->Attribute("name");
    const char* parent = p != nullptr ? p->Attribute("link") : nullptr;
    const char* child = c != nullptr ? c->Attribute("link") : nullptr;
    if (name == nullptr || parent == nullptr || child == nullptr) continue;
    const auto [it, fresh] = parent_of.emplace(child, parent);
    if (!fresh) {
      throw LoadError{"link '" + std::string(child) + "' is the child of joints '" +
                      joint_of[child] + "' and '" + name +
                      "': a closed loop (URDF describes a tree; remove one of the joints)"};
    }
    joint_of[child] = name;
  }
  // Each link has at most one parent now: walking up from any link either ends at a root or
  // comes back to where it started.
  for (const auto& [start, unused] : parent_of) {
    std::string link = start;
    for (std::size_t steps = 0; steps <= parent_of.size(); ++steps) {
      const auto up = parent_of.find(link);
      if (up == parent_of.end()) break;
      link = up->second;
      if (link == start) {
        throw LoadError{"joint '" + joint_of[start] + "' closes a loop through link '" + start +
                        "' (URDF describes a tree; remove one joint of the loop)"};
      }
    }
  }
}

}  // namespace

model::ArmModel loadArmFromString(const std::string& xml, const std::string& source_name,
                                  const ChainSpec& spec, LoadNotes* notes) {
  std::string error;
  try {
    ::urdf::ModelInterfaceSharedPtr urdf;
    std::string log;
    refuseInvalidUtf8(xml);
    refuseClosedLoops(xml);
    {
      CaptureLog capture;
      urdf = ::urdf::parseURDF(xml);
      log = capture.text();
    }
    if (urdf) return Builder(*urdf, spec, notes).build(source_name);
    error = source_name + ": URDF parse error: " + (log.empty() ? "invalid XML" : log);
  } catch (const LoadError& e) {
    error = source_name + ": " + e.message;
  } catch (const std::exception& e) {
    error = source_name + ": " + e.what();
  }
  throw std::runtime_error(error);
}

model::ArmModel loadArm(const ChainSpec& spec, LoadNotes* notes) {
  std::ifstream in(spec.urdf_path);
  if (!in) throw std::runtime_error(spec.urdf_path + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return loadArmFromString(buffer.str(), spec.urdf_path, spec, notes);
}

namespace {
model::ArmModel loadSide(const char* side, const ChainSpec& spec, LoadNotes* notes) {
  try {
    return loadArm(spec, notes);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string(side) + ": " + e.what());
  }
}
}  // namespace

model::BimanualSystem loadBimanual(const ChainSpec& left, const ChainSpec& right,
                                   const model::BimanualLayout& layout, LoadNotes* notes) {
  const model::ArmModel l = loadSide("left arm", left, notes);
  const model::ArmModel r = loadSide("right arm", right, notes);
  return model::placeArms(l, r, layout);
}

}  // namespace bimanual::urdf
