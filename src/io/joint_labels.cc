#include "conetrack/io/joint_labels.h"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <unordered_set>

#include "conetrack/core/error.h"

namespace conetrack::io {
namespace {

constexpr std::string_view kHeader = "image,joint,x,y,visible";

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

double ParseNumber(std::string_view text, const std::string& file, int line, const char* field) {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) {
    throw InputError(file, line, fmt::format("{} must be a number (got '{}')", field, text));
  }
  return value;
}

// Checks that the image just finished has all 14 joints.
void CheckComplete(const LabelledImage& image, const std::array<bool, kNumLspJoints>& seen,
                   const std::string& file, int line) {
  for (int j = 0; j < kNumLspJoints; ++j) {
    if (!seen[j]) {
      throw InputError(file, line, fmt::format("image '{}' has no row for joint '{}'", image.image,
                                               kLspJointNames[j]));
    }
  }
}

}  // namespace

int LspJointIndex(std::string_view name) {
  for (int j = 0; j < kNumLspJoints; ++j) {
    if (kLspJointNames[j] == name) return j;
  }
  return -1;
}

bool LabelledImage::Visible(std::string_view joint) const {
  const int j = LspJointIndex(joint);
  return j >= 0 && visible[j];
}

Eigen::Vector2d LabelledImage::At(std::string_view joint) const {
  const int j = LspJointIndex(joint);
  if (j < 0 || !visible[j]) {
    throw InputError(fmt::format("image '{}': joint '{}' is not labelled", image, joint));
  }
  return joints_px.col(j);
}

std::vector<LabelledImage> ReadJointLabels(const std::filesystem::path& csv) {
  const std::string file = csv.string();
  std::ifstream in(csv);
  if (!in) throw InputError(file, 0, "cannot open the joint-label file");
  std::string text;
  int line = 1;
  if (!std::getline(in, text) || text != kHeader) {
    throw InputError(file, line, fmt::format("expected the header '{}'", kHeader));
  }
  std::vector<LabelledImage> images;
  std::unordered_set<std::string> finished;
  std::array<bool, kNumLspJoints> seen{};
  while (std::getline(in, text)) {
    ++line;
    if (text.empty()) continue;
    const std::vector<std::string_view> fields = SplitFields(text);
    if (fields.size() != 5) {
      throw InputError(file, line, fmt::format("expected 5 comma-separated fields ({}), got {}",
                                               kHeader, fields.size()));
    }
    const std::string name(fields[0]);
    if (images.empty() || images.back().image != name) {
      if (!images.empty()) CheckComplete(images.back(), seen, file, line - 1);
      if (!finished.insert(name).second) {
        throw InputError(file, line, fmt::format("rows of image '{}' are not consecutive", name));
      }
      images.push_back(LabelledImage{name, {}, {}});
      seen.fill(false);
    }
    const int j = LspJointIndex(fields[1]);
    if (j < 0) throw InputError(file, line, fmt::format("unknown joint '{}'", fields[1]));
    if (seen[j]) throw InputError(file, line, fmt::format("joint '{}' given twice", fields[1]));
    seen[j] = true;
    LabelledImage& image = images.back();
    image.joints_px(0, j) = ParseNumber(fields[2], file, line, "x");
    image.joints_px(1, j) = ParseNumber(fields[3], file, line, "y");
    if (fields[4] != "0" && fields[4] != "1") {
      throw InputError(file, line, fmt::format("visible must be 0 or 1 (got '{}')", fields[4]));
    }
    image.visible[j] = fields[4] == "1";
  }
  if (!images.empty()) CheckComplete(images.back(), seen, file, line);
  return images;
}

}  // namespace conetrack::io
