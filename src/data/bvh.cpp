// BVH parser: a small recursive-descent reader over whitespace-separated tokens that
// remembers line numbers, so every error says where the file went wrong.
#include "data/bvh.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace gm {

namespace {

class Tokens {
 public:
  Tokens(const std::string& text, const std::string& source) : t_(text), src_(source) {}

  // Next token without consuming it ("" at the end).
  std::string peek() {
    skip();
    size_t e = pos_;
    while (e < t_.size() && !std::isspace(static_cast<unsigned char>(t_[e]))) ++e;
    return t_.substr(pos_, e - pos_);
  }
  std::string next(const char* expected) {
    std::string s = peek();
    if (s.empty()) fail(std::string("expected ") + expected + ", got the end of the file");
    pos_ += s.size();
    return s;
  }
  void expect(const std::string& word) {
    std::string s = next(("'" + word + "'").c_str());
    if (s != word) fail("expected '" + word + "', got '" + s + "'");
  }
  double number(const char* what) {
    std::string s = next(what);
    errno = 0;
    char* end = nullptr;
    double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
      fail(std::string("expected ") + what + " (a number), got '" + s + "'");
    return v;
  }
  // The rest of the current line (for "Frame Time:" forms and motion rows).
  std::string line() {
    while (pos_ < t_.size() && (t_[pos_] == ' ' || t_[pos_] == '\t')) ++pos_;
    size_t e = t_.find('\n', pos_);
    if (e == std::string::npos) e = t_.size();
    std::string s = t_.substr(pos_, e - pos_);
    pos_ = e;
    return s;
  }
  // Skips to the start of the next non-empty line; false at the end.
  bool nextLine() {
    skip();
    return pos_ < t_.size();
  }
  int lineNumber() const { return line_; }
  [[noreturn]] void fail(const std::string& what) const {
    throw IoError(src_ + ":" + std::to_string(line_) + ": " + what);
  }

 private:
  void skip() {
    while (pos_ < t_.size() && std::isspace(static_cast<unsigned char>(t_[pos_]))) {
      if (t_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  const std::string& t_;
  const std::string& src_;
  size_t pos_ = 0;
  int line_ = 1;
};

BvhChannel parseChannel(Tokens& tk) {
  const std::string s = tk.next("a channel name");
  static const char* names[] = {"Xposition", "Yposition", "Zposition",
                                "Xrotation", "Yrotation", "Zrotation"};
  for (int i = 0; i < 6; ++i)
    if (s == names[i]) return static_cast<BvhChannel>(i);
  tk.fail(
      "expected a channel (Xposition, Yposition, Zposition, Xrotation, Yrotation, "
      "Zrotation), got '" +
      s + "'");
}

Eigen::Vector3d parseOffset(Tokens& tk) {
  tk.expect("OFFSET");
  Eigen::Vector3d o;
  for (int k = 0; k < 3; ++k) o[k] = tk.number("an OFFSET coordinate");
  return o;
}

// JOINT/ROOT body after the name: { OFFSET CHANNELS children }.
void parseJoint(Tokens& tk, BvhClip& clip, int parent, int depth) {
  if (depth > 256) tk.fail("hierarchy nested more than 256 levels deep");
  BvhJoint j;
  j.name = tk.next("a joint name");
  j.parent = parent;
  for (const auto& o : clip.joints)
    if (o.name == j.name) tk.fail("joint name '" + j.name + "' appears twice");
  tk.expect("{");
  j.offset = parseOffset(tk);
  tk.expect("CHANNELS");
  const double n = tk.number("a channel count");
  if (n < 0 || n > 6 || n != std::floor(n)) tk.fail("expected a channel count 0..6");
  for (int k = 0; k < static_cast<int>(n); ++k) j.channels.push_back(parseChannel(tk));
  j.channel_start = clip.num_channels;
  clip.num_channels += static_cast<int>(n);
  const int me = static_cast<int>(clip.joints.size());
  clip.joints.push_back(j);
  if (parent >= 0) clip.joints[parent].children.push_back(me);
  for (;;) {
    const std::string w = tk.next("JOINT, End Site or '}'");
    if (w == "}") return;
    if (w == "JOINT") {
      parseJoint(tk, clip, me, depth + 1);
    } else if (w == "End") {
      tk.expect("Site");
      tk.expect("{");
      clip.joints[me].has_end = true;
      clip.joints[me].end_offset = parseOffset(tk);
      tk.expect("}");
    } else {
      tk.fail("expected JOINT, End Site or '}', got '" + w + "'");
    }
  }
}

// A local rotation from the joint's rotation channels, in listed order.
Eigen::Matrix3d localRotation(const BvhJoint& j, const double* row) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (size_t c = 0; c < j.channels.size(); ++c) {
    const double a = row ? row[j.channel_start + c] * M_PI / 180.0 : 0.0;
    switch (j.channels[c]) {
      case BvhChannel::Xrotation:
        R = R * Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
        break;
      case BvhChannel::Yrotation:
        R = R * Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
        break;
      case BvhChannel::Zrotation:
        R = R * Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        break;
      default:
        break;
    }
  }
  return R;
}

Eigen::Vector3d localTranslation(const BvhJoint& j, const double* row) {
  Eigen::Vector3d t = j.offset;
  if (!row) return t;
  for (size_t c = 0; c < j.channels.size(); ++c) {
    const int k = static_cast<int>(j.channels[c]);
    if (k < 3) t[k] = row[j.channel_start + c];
  }
  return t;
}

void forward(const BvhClip& clip, const double* row, BvhPose& out) {
  const size_t J = clip.joints.size();
  out.rot.resize(J);
  out.pos.resize(J);
  // Joints are stored parents-first (depth-first order of the file).
  for (size_t i = 0; i < J; ++i) {
    const BvhJoint& j = clip.joints[i];
    const Eigen::Matrix3d L = localRotation(j, row);
    const Eigen::Vector3d t = localTranslation(j, row);
    if (j.parent < 0) {
      out.rot[i] = L;
      out.pos[i] = t;
    } else {
      out.rot[i] = out.rot[j.parent] * L;
      out.pos[i] = out.pos[j.parent] + out.rot[j.parent] * t;
    }
  }
}

}  // namespace

double BvhClip::fps() const {
  if (!(frame_time > 0)) return 0;
  const double f = 1.0 / frame_time, r = std::round(f);
  return std::abs(f - r) < 1e-4 * f ? r : f;
}

int BvhClip::find(const std::string& name) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

BvhClip parseBvh(const std::string& text, const std::string& source) {
  BvhClip clip;
  clip.source = source;
  Tokens tk(text, source);
  tk.expect("HIERARCHY");
  while (tk.peek() == "ROOT") {
    tk.next("ROOT");
    parseJoint(tk, clip, -1, 0);
  }
  if (clip.joints.empty()) tk.fail("expected ROOT after HIERARCHY");
  tk.expect("MOTION");
  tk.expect("Frames:");
  const double frames = tk.number("the frame count");
  if (frames < 1 || frames != std::floor(frames) || frames > 1e8)
    tk.fail("expected a positive integer frame count");
  clip.frames = static_cast<int64_t>(frames);
  tk.expect("Frame");
  tk.expect("Time:");
  clip.frame_time = tk.number("the frame time in seconds");
  if (!(clip.frame_time > 0 && clip.frame_time < 10))
    tk.fail("expected a frame time in (0, 10) seconds");
  const int C = clip.num_channels;
  // Every value takes at least two bytes of text (a digit and a separator): a frame count
  // the file cannot hold is refused before the motion is allocated.
  if (static_cast<double>(clip.frames) * C * 2 > static_cast<double>(text.size()))
    tk.fail("'Frames: " + std::to_string(clip.frames) + "' rows of " + std::to_string(C) +
            " values cannot fit in the file's " + std::to_string(text.size()) + " bytes");
  clip.motion.resize(static_cast<size_t>(clip.frames) * C);
  for (int64_t f = 0; f < clip.frames; ++f) {
    if (!tk.nextLine())
      tk.fail("expected " + std::to_string(clip.frames) + " motion rows (Frames:), found " +
              std::to_string(f));
    const int ln = tk.lineNumber();
    std::string row = tk.line();
    const char* p = row.c_str();
    int k = 0;
    for (;;) {
      while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
      if (!*p) break;
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (end == p || !std::isfinite(v))
        throw IoError(source + ":" + std::to_string(ln) + ": motion row " + std::to_string(f + 1) +
                      ": expected a number, got '" + std::string(p).substr(0, 20) + "'");
      if (k < C) clip.motion[f * C + k] = v;
      ++k;
      p = end;
    }
    if (k != C)
      throw IoError(source + ":" + std::to_string(ln) + ": motion row " + std::to_string(f + 1) +
                    ": expected " + std::to_string(C) +
                    " values (the CHANNELS of the hierarchy), got " + std::to_string(k));
  }
  if (tk.nextLine()) tk.fail("more motion rows than 'Frames: " + std::to_string(clip.frames) + "'");
  return clip;
}

BvhClip readBvh(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open the BVH file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseBvh(ss.str(), path);
}

void bvhForward(const BvhClip& clip, int64_t frame, BvhPose& out) {
  if (frame < 0 || frame >= clip.frames)
    throw CheckError(clip.source + ": frame " + std::to_string(frame) + " outside 0.." +
                     std::to_string(clip.frames - 1));
  forward(clip, clip.row(frame), out);
}

void bvhRestPose(const BvhClip& clip, BvhPose& out) {
  forward(clip, nullptr, out);
}

}  // namespace gm
