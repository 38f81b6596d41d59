#ifndef KENNING_SERVER_FRAME_DECODER_H_
#define KENNING_SERVER_FRAME_DECODER_H_

#include <vector>

#include <nlohmann/json.hpp>

#include "reasoning/competence_service.h"
#include "server/api.h"

namespace kenning::server {

//! The frames of an assess request, in order, decoded from any of the
//! accepted forms: a JSON body (`embedding` or base64 `image`; for a batch,
//! `frames`), multipart/form-data with an `image` file part, or a raw
//! image/jpeg or image/png body with the fields as query parameters. Images
//! are size-checked, decoded, embedded and thumbnailed here. Throws a
//! Problem naming the field (400, 413, 415, 503 without an embedder).
//! `batch`: the body must hold `frames` (at most limits.max_batch_frames).
std::vector<Frame> DecodeFrames(const HttpRequest& request, const RequestContext& ctx,
                                ApiState& state, bool batch);

}  // namespace kenning::server

#endif  // KENNING_SERVER_FRAME_DECODER_H_
