#ifndef KENNING_SERVER_FRAME_DECODER_H_
#define KENNING_SERVER_FRAME_DECODER_H_

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reasoning/competence_service.h"
#include "server/api.h"
#include "server/problem.h"

namespace kenning::server {

//! The longest `context` a frame may carry, in bytes of compact JSON: it is
//! stored with every prompt the frame raises and shown to the human.
inline constexpr size_t kMaxContextBytes = 4096;

//! Refuses a frame by throwing a Problem. Called for every frame of a request
//! once its fields (robot, skill, session, context) are read and before any
//! image of the request is decoded; `at` is the prefix of the frame's fields
//! in a problem ("" or "frames[2].").
using FrameAdmission = std::function<void(const reasoning::Frame& frame, const std::string& at)>;

//! The frames of an assess request, in order, decoded from any of the
//! accepted forms: a JSON body (`embedding` or base64 `image`; for a batch,
//! `frames`), multipart/form-data with an `image` file part, or a raw
//! image/jpeg or image/png body with the fields as query parameters. A
//! frame's `skill` is folded (ontology::SkillName); "" when it names none.
//! Every frame is read and passed to `admit` first; then images are
//! size-checked, decoded, embedded and thumbnailed, each inside the
//! assessment gate (state.assess_gate) like an assessment, a batch's images
//! on up to one worker a core. Throws a Problem naming the field (400, 413,
//! 415, 503 without an embedder); in a batch, the first failing frame's
//! ("frames[2].image"), and then none of its frames is assessed.
//! `batch`: the body must hold `frames` (at most limits.max_batch_frames).
//! `problem` as one about frame `index` of a batch that was refused whole:
//! its field under "frames[index]" and its detail saying so.
Problem InBatch(size_t index, Problem problem);

std::vector<reasoning::Frame> DecodeFrames(const HttpRequest& request, const RequestContext& ctx,
                                           ApiState& state, bool batch,
                                           const FrameAdmission& admit = {});

}  // namespace kenning::server

#endif  // KENNING_SERVER_FRAME_DECODER_H_
