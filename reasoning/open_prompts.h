#ifndef KENNING_REASONING_OPEN_PROMPTS_H_
#define KENNING_REASONING_OPEN_PROMPTS_H_

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "base/status_or.h"
#include "ontology/memory_records.h"
#include "reasoning/memory.h"
#include "reasoning/model_snapshot.h"
#include "search/types.h"

namespace kenning::reasoning {

//! The human prompt a frame raised or joined.
struct PromptRef {
  int64_t id = 0;
  bool created = false;  //!< false: the frame joined an open prompt nearby
  //! The prompt it joined has waited past its skill's prompt timeout: the
  //! frame is decided by the skill's fallback (Decision::source "timeout").
  bool timed_out = false;
};

//! The pending prompts that frames can still join, by skill and robot, each
//! with its frame as a one-frame memory for CA-zero's test of nearness.
//!
//! Thread-safety: every call may come from any thread. Each (skill, robot)
//! has its own mutex, held across JoinOrRaise's store write, so an answer
//! that closes a prompt (Close) sees every frame that joined it stored;
//! frames of different robots or skills join and raise at the same time
//! (their store writes can share a commit).
class OpenPrompts {
 public:
  struct Prompt {
    int64_t id = 0;
    std::string session;
    Memory frame;            //!< the prompt's frame alone, as CA-zero compares it
    int64_t created_ms = 0;  //!< when it was raised (Unix ms), for the skill's timeout
  };

  //! A stored pending prompt as frames can join it; nullopt when its frame
  //! is not of this space's dimension.
  static std::optional<Prompt> FromStored(const VisualSpace& visual,
                                          const ontology::FeedbackPrompt& p);

  //! Adds a prompt of (skill, robot), in id order (the oldest first), unless
  //! it is open already: one loaded at start, one put back (an answer that
  //! failed, a retracted answer), or one another replica raised.
  void Add(const std::string& skill, const std::string& robot, Prompt prompt);

  //! Records that the frame joins the open prompt `prompt_id`.
  using Join = std::function<Status(int64_t prompt_id)>;
  //! Stores a new prompt for the frame.
  using Raise = std::function<StatusOr<ontology::FeedbackPrompt>()>;

  //! Under the lock: the frame with features (g, n) joins the open prompt of
  //! (skill, robot) it is most like, when CA-zero against that prompt's frame
  //! alone reaches the skill's known threshold (the older prompt on a tie);
  //! else `raise` stores a new prompt, which frames can join from then on.
  //! A prompt the store says is answered or gone (another replica's answer
  //! not applied here yet) is closed, and the frame tries the others.
  //! A write that fails sets `*status`; nullopt when no prompt was raised.
  std::optional<PromptRef> JoinOrRaise(const ModelSnapshot& snap, const std::string& skill,
                                       const std::string& robot, const search::Vector& g,
                                       const std::vector<double>& n, const Join& join,
                                       const Raise& raise, Status* status);

  //! Takes prompt `id` of (skill, robot) out, so no frame joins it any more;
  //! nullopt when it was not open.
  std::optional<Prompt> Close(const std::string& skill, const std::string& robot, int64_t id);

 private:
  struct Open {
    std::mutex mu;
    std::vector<Prompt> prompts;  // id order
  };
  //! The open prompts of (skill, robot), created empty on first use; the
  //! entry lives as long as this object.
  Open& Of(const std::string& skill, const std::string& robot);

  std::mutex mu_;                                      // guards the map, not its entries
  std::map<std::string, std::unique_ptr<Open>> open_;  // skill \x1f robot
};

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_OPEN_PROMPTS_H_
