// URDF -> ChainModel<7>. Init-time only: allocates, parses and validates, then hands back a model
// that the real-time algorithms use unchanged. Every rejection names the file and the element.
#include "bimanual/control/urdf/urdf_loader.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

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

// Mass properties of a link in its own frame, validated for physical consistency.
BodyInertia linkInertia(const ::urdf::Link& link) {
  const std::string where = "link '" + link.name + "' <inertial>";
  const ::urdf::Inertial& in = *link.inertial;
  if (!finite(in.mass) || in.mass <= 0.0) {
    throw LoadError{where + ": mass must be positive (got " + fmt(in.mass) + " kg)"};
  }
  Matrix3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!I.allFinite()) throw LoadError{where + ": inertia is not finite"};
  const Eigen::SelfAdjointEigenSolver<Matrix3> eig(I);
  const Vector3 m = eig.eigenvalues();  // ascending
  if (!(m(0) > 0.0)) {
    throw LoadError{where + ": inertia is not positive definite (principal moments " + fmt(m(0)) +
                    ", " + fmt(m(1)) + ", " + fmt(m(2)) + ")"};
  }
  if (m(0) + m(1) < m(2) * (1.0 - 1e-9)) {
    throw LoadError{where + ": inertia violates the triangle inequality (principal moments " +
                    fmt(m(0)) + " + " + fmt(m(1)) + " < " + fmt(m(2)) + ")"};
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

// Links from base to tip (both included), checked to form an unbranched chain.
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
                        "): only serial chains are supported; name a tip link"};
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
    chain.insert(chain.begin(), l);
    if (l == base.get()) break;
  }
  if (chain.front() != base.get()) {
    throw LoadError{"tip link '" + tip->name + "' is not below base link '" + base_name + "'"};
  }
  for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
    if (chain[i]->child_links.size() > 1) {
      throw LoadError{"link '" + chain[i]->name + "' branches (children " + childNames(*chain[i]) +
                      "): only serial chains are supported (a side branch's mass would be lost)"};
    }
  }
  return chain;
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
  const Vector3 a(joint.axis.x, joint.axis.y, joint.axis.z);
  if (!a.allFinite() || std::abs(a.norm() - 1.0) > 1e-6) {
    throw LoadError{where + ": <axis> must be a unit vector (got " + fmt(a.x()) + " " + fmt(a.y()) +
                    " " + fmt(a.z()) + ")"};
  }
  axis_out = a.normalized();
}

ArmModel buildModel(const ::urdf::ModelInterface& urdf, const std::string& source,
                    const ChainSpec& spec) {
  constexpr int N = hal::kArmJoints;
  const auto chain = findChain(urdf, spec);

  int actuated = 0;
  for (std::size_t i = 1; i < chain.size(); ++i) {
    const ::urdf::Joint& j = *chain[i]->parent_joint;
    if (j.type == ::urdf::Joint::REVOLUTE) {
      ++actuated;
    } else if (j.type != ::urdf::Joint::FIXED) {
      throw LoadError{"joint '" + j.name + "' has type " + jointTypeName(j.type) +
                      ": only revolute (with limits) and fixed joints are supported"};
    }
  }
  if (actuated != N) {
    throw LoadError{"the chain '" + chain.front()->name + "' -> '" + chain.back()->name + "' has " +
                    std::to_string(actuated) + " revolute joints; exactly " + std::to_string(N) +
                    " are required"};
  }
  for (const ::urdf::Link* l : chain) {
    if (l->inertial) linkInertia(*l);  // validates every link on the chain, base included
  }

  ArmModel m;
  m.source = source;
  m.base_link = chain.front()->name;
  m.X_W_base = spec.X_W_base;
  m.gravity_W = spec.gravity_W;
  if (!m.gravity_W.allFinite()) throw LoadError{"gravity is not finite"};

  int idx = -1;    // index of the joint whose body the current link belongs to
  SE3 X_ref_link;  // current link in the frame of joint idx (or of the base)
  for (std::size_t li = 1; li < chain.size(); ++li) {
    const ::urdf::Link& link = *chain[li];
    const ::urdf::Joint& joint = *link.parent_joint;
    X_ref_link = X_ref_link * toSE3(joint.parent_to_joint_origin_transform,
                                    "joint '" + joint.name + "' <origin>");
    if (joint.type == ::urdf::Joint::REVOLUTE) {
      ++idx;
      const auto u = static_cast<std::size_t>(idx);
      checkRevolute(joint, m.axis[u]);
      m.joint_names[u] = joint.name;
      m.X_parent_joint[u] = X_ref_link;
      m.q_min[idx] = joint.limits->lower;
      m.q_max[idx] = joint.limits->upper;
      m.dq_max[idx] = joint.limits->velocity;
      m.tau_max[idx] = joint.limits->effort;
      X_ref_link = SE3::Identity();
    }
    if (idx >= 0 && link.inertial) {
      mergeInertia(m.body[static_cast<std::size_t>(idx)], linkInertia(link), X_ref_link);
    }
    if (idx == N - 1) {
      if (m.num_frames >= model::kMaxFrames) {
        throw LoadError{"link '" + link.name + "': more than " + std::to_string(model::kMaxFrames) +
                        " operational frames after the last joint"};
      }
      model::Frame& f = m.frames[static_cast<std::size_t>(m.num_frames++)];
      f.name = link.name;
      f.parent_joint = N - 1;
      f.X_joint_frame = X_ref_link;
    }
  }
  return m;
}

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
                                  const ChainSpec& spec) {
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
    if (urdf) return buildModel(*urdf, source_name, spec);
    error = source_name + ": URDF parse error: " + (log.empty() ? "invalid XML" : log);
  } catch (const LoadError& e) {
    error = source_name + ": " + e.message;
  } catch (const std::exception& e) {
    error = source_name + ": " + e.what();
  }
  throw std::runtime_error(error);
}

model::ArmModel loadArm(const ChainSpec& spec) {
  std::ifstream in(spec.urdf_path);
  if (!in) throw std::runtime_error(spec.urdf_path + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return loadArmFromString(buffer.str(), spec.urdf_path, spec);
}

namespace {
model::ArmModel loadSide(const char* side, const ChainSpec& spec) {
  try {
    return loadArm(spec);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string(side) + ": " + e.what());
  }
}
}  // namespace

model::BimanualSystem loadBimanual(const ChainSpec& left, const ChainSpec& right,
                                   const model::BimanualLayout& layout) {
  const model::ArmModel l = loadSide("left arm", left);
  const model::ArmModel r = loadSide("right arm", right);
  return model::placeArms(l, r, layout);
}

}  // namespace bimanual::urdf
