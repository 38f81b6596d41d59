#ifndef KENNING_SERVER_ROBOT_LOG_H_
#define KENNING_SERVER_ROBOT_LOG_H_

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "search/types.h"

namespace kenning::server {

//! One point of a robot's timeline: an assessment, or an answer to one of
//! its prompts (then `answer` is set).
struct TimelinePoint {
  int64_t seq = 0;  //!< per robot, 1, 2, ...
  std::string time;
  std::string kind;  //!< "assessment", "answer" or "retract" (an answer taken back)
  std::string assessment_id;
  std::string skill, session;
  double p_known = 0;
  double competence = 0;  //!< signed, in [−1, 1]
  std::string verdict, action, source;
  std::optional<int64_t> prompt_id;
  bool prompt_created = false;  //!< this frame raised the prompt (an ask)
  std::optional<bool> answer;   //!< for kind "answer": competent? "retract": the answer taken back
};

struct RobotSummary {
  std::string robot;
  int64_t assessments = 0;
  std::string last_seen;
  std::optional<TimelinePoint> last;
  bool has_frame = false;  //!< a latest frame image is kept
};

//! A recent frame's embedding and verdict, for the page's embedding map.
struct RecentFrame {
  std::string robot;
  std::string verdict;
  search::Vector embedding;
};

//! The recent history of every robot, kept in memory (bounded per robot) for
//! timelines and the robots view; the durable record is the audit trail.
//! Thread-safe.
class RobotLog {
 public:
  explicit RobotLog(size_t per_robot = 5000, size_t recent_frames = 300)
      : per_robot_(per_robot), recent_frames_(recent_frames) {}

  //! `frame`: makes the frame's JPEG when asked (null: the frame had no image).
  void AddAssessment(const std::string& robot, TimelinePoint point, const search::Vector& embedding,
                     std::function<std::string()> frame);
  //! Marks an answer on the timeline of the robot that raised the prompt.
  void AddAnswer(const std::string& robot, int64_t prompt_id, bool competent, std::string time);
  //! The answer `competent` to the prompt was taken back.
  void AddRetraction(const std::string& robot, int64_t prompt_id, bool competent, std::string time);

  std::vector<RobotSummary> Robots() const;
  //! Points with seq > after, oldest first, at most `limit`; NotFound-like
  //! nullopt when the robot never reported.
  std::optional<std::vector<TimelinePoint>> Timeline(const std::string& robot, int64_t after,
                                                     size_t limit) const;
  //! The robot's latest frame (JPEG), empty when none was sent as an image.
  std::string LatestFrame(const std::string& robot) const;
  std::vector<RecentFrame> Recent() const;

 private:
  void AddHumanPoint(const std::string& robot, const char* kind, int64_t prompt_id, bool competent,
                     std::string time);
  struct Robot {
    std::deque<TimelinePoint> points;
    int64_t next_seq = 1;
    int64_t assessments = 0;
    std::function<std::string()> frame;  // the latest frame's JPEG, made when asked
  };
  const size_t per_robot_, recent_frames_;
  mutable std::mutex mu_;
  std::map<std::string, Robot> robots_;
  std::deque<RecentFrame> recent_;
};

}  // namespace kenning::server

#endif  // KENNING_SERVER_ROBOT_LOG_H_
