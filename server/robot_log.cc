#include "server/robot_log.h"

namespace kenning::server {

void RobotLog::AddAssessment(const std::string& robot, TimelinePoint point,
                             const search::Vector& embedding, std::function<std::string()> frame) {
  std::lock_guard<std::mutex> lock(mu_);
  Robot& r = robots_[robot];
  point.seq = r.next_seq++;
  point.kind = "assessment";
  ++r.assessments;
  if (frame) r.frame = std::move(frame);
  recent_.push_back({robot, point.verdict, embedding});
  while (recent_.size() > recent_frames_) recent_.pop_front();
  r.points.push_back(std::move(point));
  while (r.points.size() > per_robot_) r.points.pop_front();
}

void RobotLog::AddAnswer(const std::string& robot, int64_t prompt_id, bool competent,
                         std::string time) {
  AddHumanPoint(robot, "answer", prompt_id, competent, std::move(time));
}

void RobotLog::AddRetraction(const std::string& robot, int64_t prompt_id, bool competent,
                             std::string time) {
  AddHumanPoint(robot, "retract", prompt_id, competent, std::move(time));
}

void RobotLog::AddHumanPoint(const std::string& robot, const char* kind, int64_t prompt_id,
                             bool competent, std::string time) {
  std::lock_guard<std::mutex> lock(mu_);
  Robot& r = robots_[robot];
  TimelinePoint p;
  p.seq = r.next_seq++;
  p.kind = kind;
  p.time = std::move(time);
  p.prompt_id = prompt_id;
  p.answer = competent;
  r.points.push_back(std::move(p));
  while (r.points.size() > per_robot_) r.points.pop_front();
}

std::vector<RobotSummary> RobotLog::Robots() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<RobotSummary> out;
  for (const auto& [name, r] : robots_) {
    RobotSummary s;
    s.robot = name;
    s.assessments = r.assessments;
    s.has_frame = static_cast<bool>(r.frame);
    for (auto it = r.points.rbegin(); it != r.points.rend(); ++it) {
      if (it->kind == "assessment") {
        s.last = *it;
        s.last_seen = it->time;
        break;
      }
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::optional<std::vector<TimelinePoint>> RobotLog::Timeline(const std::string& robot,
                                                             int64_t after, size_t limit) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = robots_.find(robot);
  if (it == robots_.end()) return std::nullopt;
  std::vector<TimelinePoint> out;
  for (const TimelinePoint& p : it->second.points) {
    if (p.seq <= after) continue;
    if (out.size() >= limit) break;
    out.push_back(p);
  }
  return out;
}

std::string RobotLog::LatestFrame(const std::string& robot) const {
  std::function<std::string()> frame;
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = robots_.find(robot);
    if (it == robots_.end() || !it->second.frame) return std::string();
    frame = it->second.frame;
  }
  return frame();  // made outside the lock: it may decode and encode an image
}

std::vector<RecentFrame> RobotLog::Recent() const {
  std::lock_guard<std::mutex> lock(mu_);
  return {recent_.begin(), recent_.end()};
}

}  // namespace kenning::server
