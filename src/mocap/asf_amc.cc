#include "conetrack/mocap/asf_amc.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <unordered_map>

#include "conetrack/core/error.h"
#include "text_reader.h"

namespace conetrack::mocap {
namespace {

using internal::ParseNumber;
using internal::TextFile;
using Words = std::vector<std::string_view>;

constexpr double kMmPerInch = 25.4;
constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

struct RawBone {
  std::string name;
  int line = 0;  // of `begin`
  std::optional<Eigen::Vector3d> direction;
  std::optional<double> length;
  std::optional<Eigen::Vector3d> axis_values;
  std::string axis_order;
  std::vector<ChannelType> dofs;
  std::string dof_text;  // for messages: "rx ry rz"
  int dof_line = 0;
  std::vector<double> limit_numbers;
  int limits_line = 0;
};

struct Child {
  std::string name;
  int line = 0;
};

class AsfParser {
 public:
  explicit AsfParser(const std::filesystem::path& path) : file_(path, "ASF skeleton") {}

  Skeleton Parse();

 private:
  enum class Section { kNone, kSkipped, kUnits, kRoot, kBonedata, kHierarchy };

  [[noreturn]] void Fail(int line, const std::string& message) const {
    throw InputError(file_.name(), line, message);
  }
  void ExpectCount(const Words& w, size_t n, int line, std::string_view what) const {
    if (w.size() != n + 1)
      Fail(line, fmt::format("'{}' expects {} {}, got {}", w[0], n, what, w.size() - 1));
  }
  Eigen::Vector3d Vector(const Words& w, int line) const {
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = ParseNumber(w[i + 1], file_.name(), line, w[0]);
    return v;
  }
  ChannelType ParseChannel(std::string_view token, int line, bool root) const;
  std::string ParseAxisOrder(std::string_view token, int line) const;
  void Units(const Words& w, int line);
  void Root(const Words& w, int line);
  void BoneLine(const Words& w, std::string_view text, int line);
  void FinishBone(int line);
  void HierarchyLine(const Words& w, int line);
  void AddLimits(std::string_view text, int line);
  // C for the angles `values` (in the file's angle unit) about the axes of
  // `order`, applied in that order: order XYZ gives Rz(c) Ry(b) Rx(a).
  Eigen::Matrix3d AxisMatrix(const Eigen::Vector3d& values, const std::string& order) const;
  void AddSubtree(const std::string& name, int parent, Skeleton* skeleton,
                  std::vector<bool>* placed) const;

  TextFile file_;
  double length_multiplier_ = 1.0;  // `:units length`
  bool radians_ = false;
  bool have_root_ = false;
  std::vector<ChannelType> root_order_;
  std::string root_axis_order_ = "XYZ";
  Eigen::Vector3d root_position_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d root_orientation_ = Eigen::Vector3d::Zero();
  std::vector<RawBone> bones_;
  std::map<std::string, int> bone_index_;
  std::optional<RawBone> bone_;  // the block being read
  bool in_limits_ = false;
  bool in_hierarchy_block_ = false;
  std::map<std::string, std::vector<Child>> children_;
  std::map<std::string, int> parent_line_;  // child -> line that gave its parent
};

ChannelType AsfParser::ParseChannel(std::string_view token, int line, bool root) const {
  const std::string t = internal::Lower(token);
  if (t == "rx") return ChannelType::kXrotation;
  if (t == "ry") return ChannelType::kYrotation;
  if (t == "rz") return ChannelType::kZrotation;
  if (t == "tx") return ChannelType::kXposition;
  if (t == "ty") return ChannelType::kYposition;
  if (t == "tz") return ChannelType::kZposition;
  if (t == "l" && !root) return ChannelType::kLength;
  Fail(line, fmt::format("expected a degree of freedom ({}), got '{}'",
                         root ? "TX TY TZ RX RY RZ" : "rx ry rz tx ty tz l", token));
}

std::string AsfParser::ParseAxisOrder(std::string_view token, int line) const {
  std::string order(token);
  for (char& c : order)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  const bool valid = order.size() == 3 && order.find_first_not_of("XYZ") == std::string::npos &&
                     order[0] != order[1] && order[1] != order[2] && order[0] != order[2];
  if (!valid)
    Fail(line, fmt::format("expected an axis order (a permutation of XYZ), got '{}'", token));
  return order;
}

Eigen::Matrix3d AsfParser::AxisMatrix(const Eigen::Vector3d& values,
                                      const std::string& order) const {
  const double to_radians = radians_ ? 1.0 : 1.0 / kDegreesPerRadian;
  Eigen::Matrix3d c = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i)
    c = Eigen::AngleAxisd(values[i] * to_radians, Eigen::Vector3d::Unit(order[i] - 'X'))
            .toRotationMatrix() *
        c;
  return c;
}

void AsfParser::Units(const Words& w, int line) {
  const std::string key = internal::Lower(w[0]);
  if (key == "mass") {
    ExpectCount(w, 1, line, "number");
    ParseNumber(w[1], file_.name(), line, "mass");
  } else if (key == "length") {
    ExpectCount(w, 1, line, "number");
    length_multiplier_ = ParseNumber(w[1], file_.name(), line, "length");
    if (!(length_multiplier_ > 0))
      Fail(line, fmt::format("length: expected a number > 0, got '{}'", w[1]));
  } else if (key == "angle") {
    ExpectCount(w, 1, line, "word");
    const std::string unit = internal::Lower(w[1]);
    if (unit != "deg" && unit != "rad")
      Fail(line, fmt::format("angle: expected 'deg' or 'rad', got '{}'", w[1]));
    radians_ = unit == "rad";
  } else {
    Fail(line, fmt::format("in :units: expected mass, length or angle, got '{}'", w[0]));
  }
}

void AsfParser::Root(const Words& w, int line) {
  have_root_ = true;
  const std::string key = internal::Lower(w[0]);
  if (key == "order") {
    root_order_.clear();
    for (size_t i = 1; i < w.size(); ++i) {
      const ChannelType type = ParseChannel(w[i], line, true);
      for (ChannelType seen : root_order_)
        if (seen == type) Fail(line, fmt::format("order: '{}' appears twice", w[i]));
      root_order_.push_back(type);
    }
  } else if (key == "axis") {
    ExpectCount(w, 1, line, "word");
    root_axis_order_ = ParseAxisOrder(w[1], line);
  } else if (key == "position") {
    ExpectCount(w, 3, line, "numbers");
    root_position_ = Vector(w, line);
  } else if (key == "orientation") {
    ExpectCount(w, 3, line, "numbers");
    root_orientation_ = Vector(w, line);
  } else {
    Fail(line,
         fmt::format("in :root: expected order, axis, position or orientation, got '{}'", w[0]));
  }
}

void AsfParser::AddLimits(std::string_view text, int line) {
  std::string numbers(text);
  for (char& c : numbers)
    if (c == '(' || c == ')') c = ' ';
  Words w;
  internal::SplitWords(numbers, &w);
  for (std::string_view token : w)
    bone_->limit_numbers.push_back(internal::ParseLimit(token, file_.name(), line, "limits"));
}

void AsfParser::BoneLine(const Words& w, std::string_view text, int line) {
  const std::string key = internal::Lower(w[0]);
  if (in_limits_ && w[0].front() == '(') {
    AddLimits(text, line);
    return;
  }
  in_limits_ = false;
  if (!bone_) {
    if (key != "begin") Fail(line, fmt::format("in :bonedata: expected 'begin', got '{}'", w[0]));
    bone_.emplace();
    bone_->line = line;
    return;
  }
  if (key == "end") {
    FinishBone(line);
  } else if (key == "begin") {
    Fail(line, "expected 'end' before the next 'begin'");
  } else if (key == "id") {
    ExpectCount(w, 1, line, "integer");
    internal::ParseInteger(w[1], file_.name(), line, "id");
  } else if (key == "name") {
    ExpectCount(w, 1, line, "word");
    bone_->name = std::string(w[1]);
  } else if (key == "direction") {
    ExpectCount(w, 3, line, "numbers");
    bone_->direction = Vector(w, line);
  } else if (key == "length") {
    ExpectCount(w, 1, line, "number");
    bone_->length = ParseNumber(w[1], file_.name(), line, "length");
    if (*bone_->length < 0) Fail(line, fmt::format("length: expected >= 0, got '{}'", w[1]));
  } else if (key == "axis") {
    ExpectCount(w, 4, line, "values (3 angles and an order such as XYZ)");
    bone_->axis_values = Vector(w, line);
    bone_->axis_order = ParseAxisOrder(w[4], line);
  } else if (key == "dof") {
    bone_->dof_line = line;
    bone_->dofs.clear();
    bone_->dof_text.clear();
    for (size_t i = 1; i < w.size(); ++i) {
      const ChannelType type = ParseChannel(w[i], line, false);
      for (ChannelType seen : bone_->dofs)
        if (seen == type) Fail(line, fmt::format("dof: '{}' appears twice", w[i]));
      bone_->dofs.push_back(type);
      if (i > 1) bone_->dof_text += ' ';
      bone_->dof_text += w[i];
    }
  } else if (key == "limits") {
    in_limits_ = true;
    bone_->limits_line = line;
    bone_->limit_numbers.clear();
    AddLimits(text.substr(static_cast<size_t>(w[0].data() - text.data()) + w[0].size()), line);
  } else if (key == "bodymass" || key == "cofmass") {
    // Optional Acclaim fields that the kinematics does not use.
  } else {
    Fail(line, fmt::format("in a bone: expected id, name, direction, length, axis, dof, limits "
                           "or end, got '{}'",
                           w[0]));
  }
}

void AsfParser::FinishBone(int line) {
  RawBone& b = *bone_;
  const std::string label =
      b.name.empty() ? fmt::format("bone at line {}", b.line) : fmt::format("bone '{}'", b.name);
  const char* missing = b.name.empty()   ? "name"
                        : !b.direction   ? "direction"
                        : !b.length      ? "length"
                        : !b.axis_values ? "axis"
                                         : nullptr;
  if (missing) Fail(line, fmt::format("{}: expected '{}' before 'end'", label, missing));
  if (b.name == "root") Fail(b.line, "a bone may not be named 'root'");
  if (bone_index_.count(b.name))
    Fail(b.line, fmt::format("bone '{}' is defined twice (first at line {})", b.name,
                             bones_[bone_index_.at(b.name)].line));
  if (!b.limit_numbers.empty() && b.limit_numbers.size() != 2 * b.dofs.size())
    Fail(b.limits_line, fmt::format("{}: expected {} limits (min max) for dof '{}', got {} numbers",
                                    label, b.dofs.size(), b.dof_text, b.limit_numbers.size()));
  if (b.direction->norm() == 0 && *b.length > 0)
    Fail(b.line, fmt::format("{}: direction must not be zero", label));
  bone_index_[b.name] = static_cast<int>(bones_.size());
  bones_.push_back(std::move(b));
  bone_.reset();
}

void AsfParser::HierarchyLine(const Words& w, int line) {
  const std::string key = internal::Lower(w[0]);
  if (!in_hierarchy_block_) {
    if (key != "begin") Fail(line, fmt::format("in :hierarchy: expected 'begin', got '{}'", w[0]));
    in_hierarchy_block_ = true;
    return;
  }
  if (key == "end" && w.size() == 1) {
    in_hierarchy_block_ = false;
    return;
  }
  const std::string parent(w[0]);
  if (parent != "root" && !bone_index_.count(parent))
    Fail(line, fmt::format("bone '{}' in :hierarchy is not in :bonedata", parent));
  if (w.size() < 2) Fail(line, fmt::format("expected children after '{}'", parent));
  for (size_t i = 1; i < w.size(); ++i) {
    const std::string child(w[i]);
    if (child == "root") Fail(line, "'root' cannot be a child in :hierarchy");
    if (!bone_index_.count(child))
      Fail(line, fmt::format("bone '{}' in :hierarchy is not in :bonedata", child));
    if (parent_line_.count(child))
      Fail(line,
           fmt::format("bone '{}' already has a parent (line {})", child, parent_line_.at(child)));
    parent_line_[child] = line;
    children_[parent].push_back({child, line});
  }
}

void AsfParser::AddSubtree(const std::string& name, int parent, Skeleton* skeleton,
                           std::vector<bool>* placed) const {
  const auto it = children_.find(name);
  if (it == children_.end()) return;
  for (const Child& child : it->second) {
    const int b = bone_index_.at(child.name);
    if ((*placed)[b]) Fail(child.line, fmt::format("bone '{}' is its own ancestor", child.name));
    (*placed)[b] = true;
    const RawBone& raw = bones_[b];
    const double mm = kMmPerInch / length_multiplier_;
    Joint joint;
    joint.name = raw.name;
    joint.parent = parent;
    joint.axis = AxisMatrix(*raw.axis_values, raw.axis_order);
    const double norm = raw.direction->norm();
    joint.bone_mm = norm > 0 ? Eigen::Vector3d(*raw.direction / norm * *raw.length * mm)
                             : Eigen::Vector3d::Zero();
    joint.channels = raw.dofs;
    joint.composition = ChannelComposition::kReversedOrder;
    joint.first_channel = skeleton->num_channels;
    for (size_t k = 0; 2 * k + 1 < raw.limit_numbers.size(); ++k) {
      // Limits of angles in degrees, of translations in mm (as the values).
      const double scale = IsRotation(raw.dofs[k]) ? (radians_ ? kDegreesPerRadian : 1.0) : mm;
      joint.limits.emplace_back(raw.limit_numbers[2 * k] * scale,
                                raw.limit_numbers[2 * k + 1] * scale);
    }
    skeleton->num_channels += static_cast<int>(joint.channels.size());
    skeleton->joints.push_back(std::move(joint));
    AddSubtree(child.name, skeleton->NumJoints() - 1, skeleton, placed);
  }
}

Skeleton AsfParser::Parse() {
  Section section = Section::kNone;
  Words w;
  for (int line = 1; line <= file_.NumLines(); ++line) {
    const std::string_view text = file_.Line(line);
    if (internal::IsBlankOrComment(text)) continue;
    internal::SplitWords(text, &w);
    if (w[0].front() == ':') {
      if (bone_) Fail(line, fmt::format("bone starting at line {}: expected 'end'", bone_->line));
      if (in_hierarchy_block_) Fail(line, "in :hierarchy: expected 'end'");
      in_limits_ = false;
      const std::string key = internal::Lower(w[0]);
      section = key == ":units"       ? Section::kUnits
                : key == ":root"      ? Section::kRoot
                : key == ":bonedata"  ? Section::kBonedata
                : key == ":hierarchy" ? Section::kHierarchy
                                      : Section::kSkipped;
      if (section == Section::kHierarchy && !children_.empty())
        Fail(line, "a second :hierarchy section");
      continue;
    }
    switch (section) {
      case Section::kNone:
        Fail(line, fmt::format("expected a section keyword such as ':units', got '{}'", w[0]));
      case Section::kSkipped:
        break;
      case Section::kUnits:
        Units(w, line);
        break;
      case Section::kRoot:
        Root(w, line);
        break;
      case Section::kBonedata:
        BoneLine(w, text, line);
        break;
      case Section::kHierarchy:
        HierarchyLine(w, line);
        break;
    }
  }
  const int last = file_.NumLines();
  if (bone_)
    Fail(last,
         fmt::format("end of file in the bone starting at line {}: expected 'end'", bone_->line));
  if (in_hierarchy_block_) Fail(last, "end of file in :hierarchy: expected 'end'");
  if (!have_root_) Fail(last, "expected a :root section, found none");

  Skeleton skeleton;
  skeleton.source = file_.name();
  skeleton.format = SkeletonFormat::kAsf;
  skeleton.mm_per_file_unit = kMmPerInch / length_multiplier_;
  skeleton.file_angles_in_radians = radians_;
  Joint root;
  root.name = "root";
  root.offset_mm = root_position_ * skeleton.mm_per_file_unit;
  root.axis = AxisMatrix(root_orientation_, root_axis_order_);
  root.channels = root_order_;
  root.composition = ChannelComposition::kReversedOrder;
  skeleton.num_channels = static_cast<int>(root.channels.size());
  skeleton.joints.push_back(std::move(root));
  std::vector<bool> placed(bones_.size(), false);
  AddSubtree("root", 0, &skeleton, &placed);
  for (size_t b = 0; b < bones_.size(); ++b)
    if (!placed[b])
      Fail(bones_[b].line,
           fmt::format("bone '{}' is not connected to the root in :hierarchy", bones_[b].name));
  skeleton.CheckValid();
  return skeleton;
}

// Reads the frames of an AMC file.
class AmcParser {
 public:
  AmcParser(const std::filesystem::path& path, const Skeleton& skeleton)
      : file_(path, "AMC motion"), skeleton_(skeleton) {
    for (int j = 0; j < skeleton.NumJoints(); ++j) joint_index_[skeleton.joints[j].name] = j;
    radians_ = skeleton.file_angles_in_radians;
  }

  Animation Parse(double fps);

 private:
  [[noreturn]] void Fail(int line, const std::string& message) const {
    throw InputError(file_.name(), line, message);
  }
  void StartFrame(long number, int line);
  // Checks that the current frame has a line for every bone with dof.
  void EndFrame(int line, bool at_end_of_file) const;
  void BoneLine(const Words& w, int line);

  TextFile file_;
  const Skeleton& skeleton_;
  std::unordered_map<std::string_view, int> joint_index_;
  bool radians_ = false;
  std::vector<double> values_;  // frame after frame
  std::vector<int> seen_line_;  // per joint: line of its value line in this frame, 0 if none
  long frame_number_ = 0;
  int frames_ = 0;
};

void AmcParser::StartFrame(long number, int line) {
  if (frames_ > 0) {
    EndFrame(line, false);
    if (number != frame_number_ + 1)
      Fail(line, fmt::format("expected frame number {}, got {}", frame_number_ + 1, number));
  }
  frame_number_ = number;
  ++frames_;
  values_.resize(values_.size() + skeleton_.num_channels, 0.0);
  seen_line_.assign(skeleton_.NumJoints(), 0);
}

void AmcParser::EndFrame(int line, bool at_end_of_file) const {
  std::vector<std::string> missing;
  for (int j = 0; j < skeleton_.NumJoints(); ++j)
    if (!skeleton_.joints[j].channels.empty() && seen_line_[j] == 0)
      missing.push_back(fmt::format("'{}'", skeleton_.joints[j].name));
  if (missing.empty()) return;
  Fail(line, fmt::format("{}frame {}: expected a line for every bone with dof, missing {}",
                         at_end_of_file ? "end of file (truncated?) in " : "", frame_number_,
                         fmt::join(missing, ", ")));
}

void AmcParser::BoneLine(const Words& w, int line) {
  if (frames_ == 0) Fail(line, fmt::format("expected a frame number before bone '{}'", w[0]));
  const auto it = joint_index_.find(w[0]);
  if (it == joint_index_.end())
    Fail(line,
         fmt::format("bone '{}' is not in the skeleton's :bonedata ({})", w[0], skeleton_.source));
  const int j = it->second;
  const Joint& joint = skeleton_.joints[j];
  if (seen_line_[j])
    Fail(line, fmt::format("bone '{}' appears twice in frame {} (first at line {})", w[0],
                           frame_number_, seen_line_[j]));
  seen_line_[j] = line;
  const size_t n = joint.channels.size();
  if (w.size() - 1 != n) {
    std::string dofs;
    for (size_t k = 0; k < n; ++k) {
      if (k) dofs += ' ';
      dofs += skeleton_.ChannelName(joint.first_channel + static_cast<int>(k));
    }
    Fail(line, fmt::format("bone '{}': expected {} values ({} {}), got {}", w[0], n,
                           j == 0 ? "order" : "dof", n ? dofs : "none", w.size() - 1));
  }
  double* out = values_.data() + values_.size() - skeleton_.num_channels + joint.first_channel;
  for (size_t k = 0; k < n; ++k) {
    const double v =
        ParseNumber(w[k + 1], file_.name(), line, fmt::format("bone '{}' value {}", w[0], k + 1));
    const ChannelType type = joint.channels[k];
    out[k] =
        IsRotation(type) ? (radians_ ? v * kDegreesPerRadian : v) : v * skeleton_.mm_per_file_unit;
  }
}

Animation AmcParser::Parse(double fps) {
  Words w;
  for (int line = 1; line <= file_.NumLines(); ++line) {
    const std::string_view text = file_.Line(line);
    if (internal::IsBlankOrComment(text)) continue;
    internal::SplitWords(text, &w);
    if (w[0].front() == ':') {
      const std::string key = internal::Lower(w[0]);
      if (frames_ > 0 || w.size() != 1 ||
          (key != ":fully-specified" && key != ":degrees" && key != ":radians"))
        Fail(line, fmt::format("expected ':FULLY-SPECIFIED', ':DEGREES' or ':RADIANS' before "
                               "the first frame, got '{}'",
                               text));
      if (key == ":degrees") radians_ = false;
      if (key == ":radians") radians_ = true;
    } else if (w.size() == 1 && internal::IsInteger(w[0])) {
      StartFrame(internal::ParseInteger(w[0], file_.name(), line, "frame number"), line);
    } else {
      BoneLine(w, line);
    }
  }
  if (frames_ == 0) Fail(file_.NumLines(), "expected frames, found none");
  EndFrame(file_.NumLines(), true);
  Animation animation;
  animation.skeleton = skeleton_;
  animation.fps = fps;
  animation.source = file_.name();
  animation.values =
      Eigen::Map<const Eigen::MatrixXd>(values_.data(), skeleton_.num_channels, frames_);
  return animation;
}

}  // namespace

void AmcOptions::VisitFields(OptionVisitor& v) {
  v.Number("fps", &fps, Range::Above(0),
           "Frame rate of the AMC file (Hz), which does not record it (the shared "
           "walk30_*/jog30_* files are 30 Hz, the other CMU files 120 Hz)");
}

void AmcOptions::Check() const { CheckFieldsOf(*this, "AMC options"); }

Skeleton ReadAsf(const std::filesystem::path& path) { return AsfParser(path).Parse(); }

Animation ReadAmc(const std::filesystem::path& path, const Skeleton& skeleton,
                  const AmcOptions& options) {
  options.Check();
  skeleton.CheckValid();
  return AmcParser(path, skeleton).Parse(options.fps);
}

}  // namespace conetrack::mocap
