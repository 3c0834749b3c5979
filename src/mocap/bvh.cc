#include "conetrack/mocap/bvh.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <numbers>
#include <unordered_set>

#include "conetrack/core/error.h"
#include "conetrack/core/rotation.h"
#include "text_reader.h"

namespace conetrack::mocap {
namespace {

// 1 / Frame Time, or the nearest whole rate n when 1 / n rounds to the
// Frame Time as printed (the shared files' "0.00833333" is 1/120 s to its 8
// decimals, though it reads as 120.000048 Hz): |T - 1/n| <= half a unit of
// the last printed decimal. Rates that are not whole (29.97 Hz) stay.
double SnappedFrameRate(std::string_view text, double frame_time) {
  const size_t dot = text.find('.');
  if (dot == std::string_view::npos || text.find_first_of("eE") != std::string_view::npos) {
    return 1.0 / frame_time;
  }
  const double half_unit = 0.5 * std::pow(10.0, -static_cast<double>(text.size() - dot - 1));
  const double whole = std::round(1.0 / frame_time);
  return whole > 0 && std::abs(frame_time - 1.0 / whole) <= half_unit * (1 + 1e-9) ? whole
                                                                                  : 1.0 / frame_time;
}

using internal::ParseNumber;
using internal::TextFile;
using Words = std::vector<std::string_view>;

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

struct Token {
  std::string_view text;
  int line = 0;
};

const char* BvhChannelName(ChannelType type) {
  switch (type) {
    case ChannelType::kXposition:
      return "Xposition";
    case ChannelType::kYposition:
      return "Yposition";
    case ChannelType::kZposition:
      return "Zposition";
    case ChannelType::kXrotation:
      return "Xrotation";
    case ChannelType::kYrotation:
      return "Yrotation";
    case ChannelType::kZrotation:
      return "Zrotation";
    case ChannelType::kLength:
      break;
  }
  return nullptr;
}

class BvhParser {
 public:
  BvhParser(const std::filesystem::path& path, double mm_per_unit)
      : file_(path, "BVH file"), mm_per_unit_(mm_per_unit) {}

  Animation Parse();

 private:
  [[noreturn]] void Fail(int line, const std::string& message) const {
    throw InputError(file_.name(), line, message);
  }
  const Token& Next(std::string_view expected) {
    if (next_ >= tokens_.size())
      Fail(last_hierarchy_line_, fmt::format("end of HIERARCHY: expected {}", expected));
    return tokens_[next_++];
  }
  void Expect(std::string_view word, std::string_view after) {
    const Token& t = Next(fmt::format("'{}'", word));
    if (t.text != word) Fail(t.line, fmt::format("expected '{}'{}, got '{}'", word, after, t.text));
  }
  Eigen::Vector3d Offset(std::string_view joint) {
    Expect("OFFSET", fmt::format(" in joint '{}'", joint));
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      const Token& t = Next("an OFFSET number");
      v[i] = ParseNumber(t.text, file_.name(), t.line, fmt::format("joint '{}' OFFSET", joint));
    }
    return v * mm_per_unit_;
  }
  void TokeniseHierarchy();
  void JointBody(const std::string& name, int parent, int name_line);
  void AddEndSite(int parent, int line);
  void Motion();

  TextFile file_;
  double mm_per_unit_;
  std::vector<Token> tokens_;
  size_t next_ = 0;
  int motion_line_ = 0;
  int last_hierarchy_line_ = 0;
  Skeleton skeleton_;
  std::unordered_set<std::string> names_;
  Animation animation_;
};

void BvhParser::TokeniseHierarchy() {
  Words w;
  for (int line = 1; line <= file_.NumLines(); ++line) {
    internal::SplitWords(file_.Line(line), &w);
    if (!w.empty() && w[0] == "MOTION") {
      motion_line_ = line;
      return;
    }
    if (!w.empty()) last_hierarchy_line_ = line;
    for (std::string_view word : w) tokens_.push_back({word, line});
  }
  Fail(file_.NumLines(), "expected a MOTION section, found none");
}

void BvhParser::AddEndSite(int parent, int line) {
  Joint site;
  site.name = skeleton_.joints[parent].name + "_end";
  for (int k = 2; names_.count(site.name); ++k)
    site.name = fmt::format("{}_end{}", skeleton_.joints[parent].name, k);
  names_.insert(site.name);
  site.parent = parent;
  site.end_site = true;
  site.first_channel = skeleton_.num_channels;
  Expect("{", fmt::format(" after 'End Site' of joint '{}'", skeleton_.joints[parent].name));
  site.offset_mm = Offset(site.name);
  Expect("}", fmt::format(" to close the End Site of '{}' (line {})", skeleton_.joints[parent].name,
                          line));
  skeleton_.joints.push_back(std::move(site));
}

void BvhParser::JointBody(const std::string& name, int parent, int name_line) {
  if (!names_.insert(name).second) Fail(name_line, fmt::format("joint '{}' appears twice", name));
  Expect("{", fmt::format(" after joint '{}'", name));
  Joint joint;
  joint.name = name;
  joint.parent = parent;
  joint.composition = ChannelComposition::kListedOrder;
  joint.first_channel = skeleton_.num_channels;
  joint.offset_mm = Offset(name);
  if (next_ < tokens_.size() && tokens_[next_].text == "CHANNELS") {
    ++next_;
    const Token& count = Next("a channel count");
    const long n = internal::ParseInteger(count.text, file_.name(), count.line,
                                          fmt::format("joint '{}' CHANNELS", name));
    if (n < 0 || n > 6)
      Fail(count.line, fmt::format("joint '{}': expected 0 to 6 CHANNELS, got {}", name, n));
    for (long i = 0; i < n; ++i) {
      const Token& t = Next("a channel name");
      static constexpr ChannelType kTypes[] = {ChannelType::kXposition, ChannelType::kYposition,
                                               ChannelType::kZposition, ChannelType::kXrotation,
                                               ChannelType::kYrotation, ChannelType::kZrotation};
      bool found = false;
      for (ChannelType type : kTypes) {
        if (t.text != BvhChannelName(type)) continue;
        for (ChannelType seen : joint.channels)
          if (seen == type)
            Fail(t.line, fmt::format("joint '{}': channel '{}' appears twice", name, t.text));
        joint.channels.push_back(type);
        found = true;
      }
      if (!found)
        Fail(t.line, fmt::format("joint '{}': expected {} channel names (Xposition, Yposition, "
                                 "Zposition, Xrotation, Yrotation, Zrotation), got '{}'",
                                 name, n, t.text));
    }
  }
  skeleton_.num_channels += static_cast<int>(joint.channels.size());
  skeleton_.joints.push_back(std::move(joint));
  const int index = skeleton_.NumJoints() - 1;
  while (true) {
    const Token& t = Next(fmt::format("JOINT, End Site or '}}' in joint '{}'", name));
    if (t.text == "}") return;
    if (t.text == "JOINT") {
      const Token& child = Next("a joint name");
      JointBody(std::string(child.text), index, child.line);
    } else if (t.text == "End") {
      Expect("Site", " after 'End'");
      AddEndSite(index, t.line);
    } else {
      Fail(t.line,
           fmt::format("in joint '{}': expected JOINT, End Site or '}}', got '{}'", name, t.text));
    }
  }
}

void BvhParser::Motion() {
  Words w;
  int line = motion_line_ + 1;
  const auto next_line = [&](std::string_view expected) {
    while (line <= file_.NumLines() && internal::IsBlankOrComment(file_.Line(line))) ++line;
    if (line > file_.NumLines())
      Fail(file_.NumLines(), fmt::format("end of file: expected {}", expected));
    internal::SplitWords(file_.Line(line), &w);
  };
  next_line("'Frames: N'");
  if (w.size() != 2 || w[0] != "Frames:")
    Fail(line, fmt::format("expected 'Frames: N', got '{}'", file_.Line(line)));
  const long frames = internal::ParseInteger(w[1], file_.name(), line, "Frames:");
  if (frames < 0) Fail(line, fmt::format("Frames: expected >= 0, got {}", frames));
  const int frames_line = line;
  ++line;
  next_line("'Frame Time: SECONDS'");
  if (w.size() != 3 || w[0] != "Frame" || w[1] != "Time:")
    Fail(line, fmt::format("expected 'Frame Time: SECONDS', got '{}'", file_.Line(line)));
  const double frame_time = ParseNumber(w[2], file_.name(), line, "Frame Time:");
  if (!(frame_time > 0)) Fail(line, fmt::format("Frame Time: expected > 0, got {}", w[2]));
  animation_.fps = SnappedFrameRate(w[2], frame_time);
  ++line;

  const int n = skeleton_.num_channels;
  animation_.values.resize(n, frames);
  long frame = 0;
  for (; line <= file_.NumLines(); ++line) {
    const std::string_view text = file_.Line(line);
    if (internal::IsBlankOrComment(text)) continue;
    if (frame == frames)
      Fail(line, fmt::format("expected {} frames (Frames: at line {}), found more lines", frames,
                             frames_line));
    internal::SplitWords(text, &w);
    if (static_cast<int>(w.size()) != n)
      Fail(line, fmt::format("frame {}: expected {} values (one per channel), got {}", frame + 1, n,
                             w.size()));
    for (int c = 0; c < n; ++c) {
      const double v =
          ParseNumber(w[c], file_.name(), line, fmt::format("frame {} value {}", frame + 1, c + 1));
      animation_.values(c, frame) = v;
    }
    ++frame;
  }
  if (frame < frames)
    Fail(file_.NumLines(),
         fmt::format("end of file (truncated?): expected {} frames (Frames: at line {}), got {}",
                     frames, frames_line, frame));
  // Positions to mm, row by row.
  for (const Joint& joint : skeleton_.joints)
    for (size_t k = 0; k < joint.channels.size(); ++k)
      if (!IsRotation(joint.channels[k]))
        animation_.values.row(joint.first_channel + static_cast<int>(k)) *= mm_per_unit_;
}

Animation BvhParser::Parse() {
  TokeniseHierarchy();
  skeleton_.source = file_.name();
  skeleton_.format = SkeletonFormat::kBvh;
  skeleton_.mm_per_file_unit = mm_per_unit_;
  Expect("HIERARCHY", " at the start of the file");
  Expect("ROOT", " after HIERARCHY");
  const Token& root = Next("the root's name");
  JointBody(std::string(root.text), -1, root.line);
  if (next_ < tokens_.size())
    Fail(tokens_[next_].line,
         fmt::format("expected MOTION after the root joint's '}}', got '{}'", tokens_[next_].text));
  skeleton_.CheckValid();
  Motion();
  animation_.skeleton = std::move(skeleton_);
  animation_.source = file_.name();
  return std::move(animation_);
}

// A joint written exactly as it is (BVH skeletons): no axis, no bone vector,
// channels composed in listed order, no length channel.
bool WritableAsIs(const Joint& joint) {
  if (!joint.axis.isIdentity(0.0) || !joint.bone_mm.isZero(0.0) ||
      joint.composition != ChannelComposition::kListedOrder)
    return false;
  for (ChannelType type : joint.channels)
    if (type == ChannelType::kLength) return false;
  return true;
}

class BvhWriter {
 public:
  BvhWriter(const Animation& animation, const BvhWriteOptions& options)
      : animation_(animation),
        skeleton_(animation.skeleton),
        unit_mm_(options.mm_per_unit > 0 ? options.mm_per_unit
                                         : animation.skeleton.mm_per_file_unit),
        decimals_(options.decimals),
        children_(skeleton_.NumJoints()) {
    for (int j = 1; j < skeleton_.NumJoints(); ++j)
      children_[skeleton_.joints[j].parent].push_back(j);
    as_is_ = true;
    for (const Joint& joint : skeleton_.joints) as_is_ = as_is_ && WritableAsIs(joint);
  }

  std::string Write(const std::string& path) {
    if (!as_is_) CheckConvertible(path);
    Text("HIERARCHY\n");
    WriteJoint(0, 0);
    Text("MOTION\n");
    Text(fmt::format("Frames: {}\n", animation_.NumFrames()));
    Text(fmt::format("Frame Time: {:.8f}\n", 1.0 / animation_.fps));
    for (int f = 0; f < animation_.NumFrames(); ++f) WriteFrame(animation_.values.col(f));
    return std::string(out_.data(), out_.size());
  }

 private:
  void Text(std::string_view s) { out_.append(s.data(), s.data() + s.size()); }
  void Number(double v) { fmt::format_to(std::back_inserter(out_), "{:.{}f}", v, decimals_); }
  void Indent(int depth) {
    for (int i = 0; i < depth; ++i) out_.push_back('\t');
  }
  void Offset(const Eigen::Vector3d& mm, int depth) {
    Indent(depth);
    Text("OFFSET");
    for (int i = 0; i < 3; ++i) {
      out_.push_back(' ');
      Number(mm[i] / unit_mm_);
    }
    out_.push_back('\n');
  }

  void CheckConvertible(const std::string& path) const {
    for (int j = 1; j < skeleton_.NumJoints(); ++j)
      for (ChannelType type : skeleton_.joints[j].channels)
        if (!IsRotation(type))
          throw InputError(path, 0,
                           fmt::format("cannot write bone '{}' of {} as BVH: it has translation "
                                       "or length dofs (only the root may translate)",
                                       skeleton_.joints[j].name, skeleton_.source));
  }

  void WriteJoint(int j, int depth) {
    const Joint& joint = skeleton_.joints[j];
    Indent(depth);
    if (joint.end_site) {
      Text("End Site\n");
    } else {
      Text(fmt::format("{} {}\n", j == 0 ? "ROOT" : "JOINT", joint.name));
    }
    Indent(depth);
    Text("{\n");
    // Converted ASF bones start at the parent's distal end: OFFSET = parent bone + offset.
    const Eigen::Vector3d offset =
        j == 0 || as_is_
            ? joint.offset_mm
            : Eigen::Vector3d(skeleton_.joints[joint.parent].bone_mm + joint.offset_mm);
    Offset(offset, depth + 1);
    if (!joint.end_site) {
      Indent(depth + 1);
      if (as_is_) {
        Text(fmt::format("CHANNELS {}", joint.channels.size()));
        for (ChannelType type : joint.channels) Text(fmt::format(" {}", BvhChannelName(type)));
        Text("\n");
      } else if (j == 0) {
        Text("CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n");
      } else {
        Text("CHANNELS 3 Zrotation Xrotation Yrotation\n");
      }
    }
    for (int child : children_[j]) WriteJoint(child, depth + 1);
    if (!as_is_ && children_[j].empty()) {
      // The distal end of a converted leaf bone.
      Indent(depth + 1);
      Text("End Site\n");
      Indent(depth + 1);
      Text("{\n");
      Offset(joint.bone_mm, depth + 2);
      Indent(depth + 1);
      Text("}\n");
    }
    Indent(depth);
    Text("}\n");
  }

  void WriteFrame(const Eigen::Ref<const Eigen::VectorXd>& frame) {
    bool first = true;
    const auto value = [&](double v) {
      if (!first) out_.push_back(' ');
      first = false;
      Number(v);
    };
    for (int j = 0; j < skeleton_.NumJoints(); ++j) {
      const Joint& joint = skeleton_.joints[j];
      if (as_is_) {
        for (size_t k = 0; k < joint.channels.size(); ++k) {
          const double v = frame[joint.first_channel + static_cast<int>(k)];
          value(IsRotation(joint.channels[k]) ? v : v / unit_mm_);
        }
        continue;
      }
      if (j == 0) {
        Eigen::Vector3d translation = Eigen::Vector3d::Zero();
        for (size_t k = 0; k < joint.channels.size(); ++k)
          if (!IsRotation(joint.channels[k]))
            translation[ChannelAxis(joint.channels[k])] +=
                frame[joint.first_channel + static_cast<int>(k)];
        for (int i = 0; i < 3; ++i) value(translation[i] / unit_mm_);
      }
      const Eigen::Vector3d zxy = MatrixToEuler(LocalRotation(joint, frame), "ZXY");
      for (int i = 0; i < 3; ++i) value(zxy[i] * kDegreesPerRadian);
    }
    out_.push_back('\n');
  }

  const Animation& animation_;
  const Skeleton& skeleton_;
  double unit_mm_;
  int decimals_;
  std::vector<std::vector<int>> children_;
  bool as_is_ = true;
  fmt::memory_buffer out_;
};

}  // namespace

void BvhReadOptions::VisitFields(OptionVisitor& v) {
  v.Number("mm_per_unit", &mm_per_unit, Range::Above(0),
           "Length of one file unit (mm), which BVH does not record (the shared CMU BVH files "
           "are in cm: 10)");
}

void BvhReadOptions::Check() const {
  // Said without the table's "finite and" (tests/mocap/bvh_test pins it).
  if (!(mm_per_unit > 0) || !std::isfinite(mm_per_unit))
    throw InputError(fmt::format("BVH mm_per_unit must be > 0 (got {})", mm_per_unit));
  CheckFieldsOf(*this, "BVH read options");
}

void BvhWriteOptions::VisitFields(OptionVisitor& v) {
  v.Number("mm_per_unit", &mm_per_unit, Range::AtLeast(0).Note("0: the skeleton's unit"),
           "Length of one unit of the written file (mm); 0 = the skeleton's own unit (read the "
           "file back with the same mm_per_unit)");
  v.Integer("decimals", &decimals, Range::Closed(0, 17),
            "Digits after the decimal point of positions (file units) and angles (deg)");
}

void BvhWriteOptions::Check() const { CheckFieldsOf(*this, "BVH write options"); }

Animation ReadBvh(const std::filesystem::path& path, const BvhReadOptions& options) {
  options.Check();
  return BvhParser(path, options.mm_per_unit).Parse();
}

void WriteBvh(const std::filesystem::path& path, const Animation& animation,
              const BvhWriteOptions& options) {
  options.Check();
  animation.skeleton.CheckValid();
  if (!(animation.fps > 0))
    throw InputError(path.string(), 0,
                     fmt::format("cannot write BVH: fps {} is not > 0", animation.fps));
  const std::string text = BvhWriter(animation, options).Write(path.string());
  const std::filesystem::path parent = path.parent_path();
  std::error_code ec;
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
    throw InputError(
        path.string(), 0,
        fmt::format("cannot write BVH: directory '{}' does not exist", parent.string()));
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out)
    throw InputError(path.string(), 0, fmt::format("cannot write BVH: {}", std::strerror(errno)));
  out << text;
  out.close();
  if (!out) throw InputError(path.string(), 0, "cannot write BVH (write failed)");
}

}  // namespace conetrack::mocap
