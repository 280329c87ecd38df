#include "core/data/bvh_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/common/input_limits.h"

namespace gesturegen {

namespace {

struct Token {
  std::string text;
  int line;  // 1-based
};

std::string line_field(int line) { return "line " + std::to_string(line); }

// Splits the text into lines (\n, \r\n or \r).
std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string current;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n' || c == '\r') {
      lines.push_back(current);
      current.clear();
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
    } else {
      current += c;
    }
  }
  if (!current.empty()) lines.push_back(current);
  return lines;
}

// Whitespace-separated tokens; braces are tokens of their own even when glued to a name.
void tokenize_line(const std::string& line, int line_number, std::vector<Token>& out) {
  std::string current;
  auto flush = [&] {
    if (!current.empty()) out.push_back({current, line_number});
    current.clear();
  };
  for (char c : line) {
    if (c == ' ' || c == '\t' || c == '\f' || c == '\v') {
      flush();
    } else if (c == '{' || c == '}') {
      flush();
      out.push_back({std::string(1, c), line_number});
    } else {
      current += c;
    }
  }
  flush();
}

bool parse_double(const std::string& text, double& value) {
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;  // from_chars does not take a leading '+'
  const auto result = std::from_chars(begin, end, value);
  return result.ec == std::errc() && result.ptr == end && std::isfinite(value);
}

std::optional<BvhChannel> channel_from_name(std::string name) {
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
  if (name == "xposition") return BvhChannel::Xposition;
  if (name == "yposition") return BvhChannel::Yposition;
  if (name == "zposition") return BvhChannel::Zposition;
  if (name == "xrotation") return BvhChannel::Xrotation;
  if (name == "yrotation") return BvhChannel::Yrotation;
  if (name == "zrotation") return BvhChannel::Zrotation;
  return std::nullopt;
}

class HierarchyParser {
 public:
  HierarchyParser(const std::vector<Token>& tokens, const std::string& source, int last_line)
      : tokens_(tokens), source_(source), last_line_(last_line) {}

  void parse(BvhMotion& motion) {
    expect("HIERARCHY");
    while (pos_ < tokens_.size() && tokens_[pos_].text == "ROOT") {
      ++pos_;
      parse_joint(motion, -1, 1);
    }
    if (motion.rig.joints.empty()) fail_here("expected ROOT after HIERARCHY");
    if (pos_ < tokens_.size()) fail(tokens_[pos_].line, "unexpected \"" + tokens_[pos_].text + "\" after the hierarchy");
  }

 private:
  [[noreturn]] void fail(int line, const std::string& problem) const {
    throw InputError(source_, line_field(line), problem);
  }
  [[noreturn]] void fail_here(const std::string& problem) const {
    if (pos_ < tokens_.size()) fail(tokens_[pos_].line, problem);
    fail(last_line_, "the file ends too early: " + problem);
  }
  const Token& next(const std::string& what) {
    if (pos_ >= tokens_.size()) fail(last_line_, "the file ends too early: expected " + what);
    return tokens_[pos_++];
  }
  void expect(const std::string& word) {
    const Token& token = next("\"" + word + "\"");
    if (token.text != word) fail(token.line, "expected \"" + word + "\", found \"" + token.text + "\"");
  }
  double number(const std::string& what) {
    const Token& token = next(what);
    double value = 0;
    if (!parse_double(token.text, value))
      fail(token.line, what + " must be a finite number, found \"" + token.text + "\"");
    return value;
  }
  Eigen::Vector3d offset() {
    expect("OFFSET");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = number("OFFSET value");
    return v;
  }

  // depth: 1 for a ROOT, one more per enclosing joint. Joints nest by recursion, so the depth
  // and the joint count are limited (input_limits.h) before the stack or memory could run out.
  void parse_joint(BvhMotion& motion, int parent, int depth) {
    const Token& name = next("a joint name");
    if (name.text == "{") fail(name.line, "the joint has no name");
    if (depth > limits::kMaxJointDepth)
      fail(name.line, "joints nest more than " + std::to_string(limits::kMaxJointDepth) + " deep");
    if (motion.joint_count() >= limits::kMaxBvhJoints)
      fail(name.line, "the hierarchy has more than " + std::to_string(limits::kMaxBvhJoints) + " joints");
    const int index = motion.joint_count();
    RigJoint joint;
    joint.name = name.text;
    joint.parent = parent;
    joint.source_index = index;
    expect("{");
    joint.rest_translation = offset().cast<float>();
    motion.rig.joints.push_back(joint);
    motion.end_sites.emplace_back();
    motion.first_column.push_back(column_);
    motion.channels.emplace_back();

    expect("CHANNELS");
    const Token& count_token = next("the channel count");
    int count = -1;
    {
      const auto result = std::from_chars(count_token.text.data(), count_token.text.data() + count_token.text.size(), count);
      if (result.ec != std::errc() || result.ptr != count_token.text.data() + count_token.text.size() || count < 0 || count > 6)
        fail(count_token.line, "CHANNELS count must be a whole number from 0 to 6, found \"" + count_token.text + "\"");
    }
    std::vector<BvhChannel> channels;
    for (int c = 0; c < count; ++c) {
      const Token& channel_token = next("a channel name");
      const auto channel = channel_from_name(channel_token.text);
      if (!channel)
        fail(channel_token.line, "unknown channel \"" + channel_token.text + "\" on joint \"" + joint.name +
                                     "\" (expected X/Y/Z position or rotation)");
      if (std::find(channels.begin(), channels.end(), *channel) != channels.end())
        fail(channel_token.line, "channel \"" + channel_token.text + "\" appears twice on joint \"" + joint.name + "\"");
      channels.push_back(*channel);
    }
    motion.channels[index] = channels;
    column_ += count;

    while (true) {
      const Token& token = next("\"}\" closing joint \"" + joint.name + "\"");
      if (token.text == "}") return;
      if (token.text == "JOINT") {
        parse_joint(motion, index, depth + 1);
      } else if (token.text == "End") {
        expect("Site");
        expect("{");
        const Eigen::Vector3d end = offset();
        expect("}");
        motion.end_sites[index] = end;
      } else {
        fail(token.line, "expected JOINT, End Site or \"}\" in joint \"" + joint.name + "\", found \"" + token.text + "\"");
      }
    }
  }

  const std::vector<Token>& tokens_;
  const std::string& source_;
  int last_line_;
  size_t pos_ = 0;
  int column_ = 0;
};

// "Frames: 12" / "Frame Time: 0.0333" — the label, then the value, on one line.
std::string value_after_label(const std::string& line, const std::string& label) {
  size_t i = 0;
  while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
  if (line.compare(i, label.size(), label) != 0) return {};
  std::string rest = line.substr(i + label.size());
  const size_t first = rest.find_first_not_of(" \t");
  const size_t last = rest.find_last_not_of(" \t");
  return first == std::string::npos ? std::string() : rest.substr(first, last - first + 1);
}

bool is_blank(const std::string& line) {
  return std::all_of(line.begin(), line.end(), [](unsigned char c) { return std::isspace(c); });
}

Eigen::Quaterniond axis_rotation(BvhChannel channel, double degrees) {
  const double radians = degrees * M_PI / 180.0;
  switch (channel) {
    case BvhChannel::Xrotation: return Eigen::Quaterniond(Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitX()));
    case BvhChannel::Yrotation: return Eigen::Quaterniond(Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitY()));
    case BvhChannel::Zrotation: return Eigen::Quaterniond(Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitZ()));
    default: return Eigen::Quaterniond::Identity();
  }
}

}  // namespace

int BvhMotion::joint_index(const std::string& name) const {
  for (int j = 0; j < joint_count(); ++j)
    if (rig.joints[j].name == name) return j;
  if (name.size() > 1 && name[0] == '#') {
    for (int j = 0; j < joint_count(); ++j)
      if ("#" + std::to_string(rig.joints[j].source_index) == name) return j;
  }
  return -1;
}

std::vector<std::string> BvhMotion::joint_names() const {
  std::vector<std::string> names;
  for (const RigJoint& joint : rig.joints) names.push_back(joint.name);
  return names;
}

std::vector<BvhLocalPose> BvhMotion::local_poses(int frame) const {
  std::vector<BvhLocalPose> poses(joint_count());
  for (int j = 0; j < joint_count(); ++j) {
    BvhLocalPose& pose = poses[j];
    pose.translation = rig.joints[j].rest_translation.cast<double>();
    int column = first_column[j];
    for (BvhChannel channel : channels[j]) {
      const double value = values(frame, column++);
      switch (channel) {
        case BvhChannel::Xposition: pose.translation.x() = value; break;
        case BvhChannel::Yposition: pose.translation.y() = value; break;
        case BvhChannel::Zposition: pose.translation.z() = value; break;
        default: pose.rotation = pose.rotation * axis_rotation(channel, value); break;
      }
    }
    pose.rotation.normalize();
  }
  return poses;
}

BvhWorldPositions forward_kinematics(const BvhMotion& motion, const std::vector<BvhLocalPose>& local) {
  const int n = motion.joint_count();
  std::vector<Eigen::Quaterniond> world_rotation(n);
  BvhWorldPositions world;
  world.joints.resize(n);
  world.end_sites.resize(n);
  for (int j = 0; j < n; ++j) {
    const int parent = motion.rig.joints[j].parent;
    if (parent < 0) {
      world_rotation[j] = local[j].rotation;
      world.joints[j] = local[j].translation;
    } else {
      world_rotation[j] = world_rotation[parent] * local[j].rotation;
      world.joints[j] = world.joints[parent] + world_rotation[parent] * local[j].translation;
    }
    if (motion.end_sites[j]) world.end_sites[j] = world.joints[j] + world_rotation[j] * *motion.end_sites[j];
  }
  return world;
}

std::vector<BvhLocalPose> sample_local_poses(const BvhMotion& motion, double time_s) {
  const int last = motion.frame_count() - 1;
  const double position = std::clamp(time_s / motion.frame_time_s, 0.0, static_cast<double>(last));
  const int before = std::min(static_cast<int>(std::floor(position)), last);
  const double weight = position - before;
  if (before >= last || weight < 1e-9) return motion.local_poses(before);
  std::vector<BvhLocalPose> a = motion.local_poses(before);
  const std::vector<BvhLocalPose> b = motion.local_poses(before + 1);
  for (size_t j = 0; j < a.size(); ++j) {
    a[j].translation = (1.0 - weight) * a[j].translation + weight * b[j].translation;
    a[j].rotation = a[j].rotation.slerp(weight, b[j].rotation);  // takes the shorter arc
  }
  return a;
}

BvhMotion parse_bvh(const std::string& text, const std::string& source) {
  const std::vector<std::string> lines = split_lines(text);
  // The hierarchy runs up to the line that starts with MOTION.
  size_t motion_line = lines.size();
  for (size_t i = 0; i < lines.size(); ++i)
    if (std::vector<Token> words; tokenize_line(lines[i], 0, words), !words.empty() && words[0].text == "MOTION") {
      motion_line = i;
      break;
    }
  std::vector<Token> tokens;
  for (size_t i = 0; i < motion_line; ++i) tokenize_line(lines[i], static_cast<int>(i + 1), tokens);
  if (tokens.empty()) throw InputError(source, "", "is empty or not a BVH file (no HIERARCHY)");

  BvhMotion motion;
  HierarchyParser(tokens, source, static_cast<int>(std::max<size_t>(motion_line, 1))).parse(motion);
  if (motion_line >= lines.size())
    throw InputError(source, line_field(static_cast<int>(lines.size())), "the file ends too early: no MOTION section");

  // Skip blank lines between the headers.
  size_t i = motion_line + 1;
  auto next_nonblank = [&](const std::string& what) -> const std::string& {
    while (i < lines.size() && is_blank(lines[i])) ++i;
    if (i >= lines.size())
      throw InputError(source, line_field(static_cast<int>(lines.size())), "the file ends too early: expected " + what);
    return lines[i];
  };
  const std::string frames_text = value_after_label(next_nonblank("\"Frames:\""), "Frames:");
  const int frames_line = static_cast<int>(i + 1);
  double frames_value = 0;
  if (!parse_double(frames_text, frames_value) || frames_value < 0 || frames_value != std::floor(frames_value))
    throw InputError(source, line_field(frames_line), "expected \"Frames: N\" with a whole number N");
  ++i;
  const std::string time_text = value_after_label(next_nonblank("\"Frame Time:\""), "Frame Time:");
  const int time_line = static_cast<int>(i + 1);
  if (!parse_double(time_text, motion.frame_time_s) || motion.frame_time_s <= 0)
    throw InputError(source, line_field(time_line), "expected \"Frame Time: T\" with T > 0 seconds");
  ++i;

  int channel_count = 0;
  for (const auto& channels : motion.channels) channel_count += static_cast<int>(channels.size());
  // The values are kept as they are read, so memory follows what the file holds, not what its
  // Frames line promises (a 64-byte file may promise a billion frames); the promise is checked
  // line by line. Each value takes at least 2 bytes (a digit and a separator or line end).
  size_t bytes_left = 0;
  for (size_t k = i; k < lines.size(); ++k) bytes_left += lines[k].size() + 1;
  std::vector<double> table;
  table.reserve(static_cast<size_t>(std::min(frames_value * channel_count, double(bytes_left / 2))));
  std::vector<Token> numbers;
  int frame_count = 0;
  for (; frame_count < frames_value; ++frame_count) {
    const int f = frame_count;
    while (i < lines.size() && is_blank(lines[i])) ++i;
    if (i >= lines.size())
      throw InputError(source, line_field(static_cast<int>(lines.size())),
                       "the file ends too early: Frames says " + frames_text + " but only " + std::to_string(f) +
                           " frame lines follow (truncated?)");
    const int line_number = static_cast<int>(i + 1);
    numbers.clear();
    tokenize_line(lines[i], line_number, numbers);
    if (static_cast<int>(numbers.size()) != channel_count)
      throw InputError(source, line_field(line_number),
                       "frame " + std::to_string(f) + " has " + std::to_string(numbers.size()) +
                           " values but the hierarchy has " + std::to_string(channel_count) + " channels");
    for (int c = 0; c < channel_count; ++c) {
      double value = 0;
      if (!parse_double(numbers[c].text, value))
        throw InputError(source, line_field(line_number),
                         "value " + std::to_string(c + 1) + " of frame " + std::to_string(f) +
                             " is not a finite number (\"" + numbers[c].text + "\")");
      table.push_back(value);
    }
    ++i;
  }
  motion.values = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      table.data(), frame_count, channel_count);
  while (i < lines.size() && is_blank(lines[i])) ++i;
  if (i < lines.size())
    throw InputError(source, line_field(static_cast<int>(i + 1)),
                     "more frame lines than \"Frames: " + frames_text + "\" announces");
  return motion;
}

BvhMotion read_bvh(const std::filesystem::path& path) { return parse_bvh(read_whole_file(path), path.string()); }

}  // namespace gesturegen
