#include "server/frame_decoder.h"

#include <cmath>
#include <span>

#include "base/base64.h"
#include "embeddings/image_decoder.h"
#include "embeddings/thumbnail.h"
#include "ontology/json_mapping.h"
#include "server/embedding_json.h"
#include "server/json_body.h"
#include "server/problem.h"

namespace kenning::server {
namespace {

using nlohmann::json;

// Robot, skill and session: printable, bounded, so they are safe in logs,
// audit rows and the page.
std::string Identifier(const std::optional<std::string>& value, const char* field, bool required) {
  if (!value || value->empty()) {
    if (required)
      throw Problem(400, "invalid-input", std::string("field '") + field + "' is required", field);
    return "";
  }
  if (value->size() > 128) {
    throw Problem(400, "invalid-input",
                  std::string("field '") + field + "' is longer than 128 bytes", field);
  }
  for (unsigned char c : *value) {
    if (c < 0x20 || c == 0x7f) {
      throw Problem(400, "invalid-input",
                    std::string("field '") + field + "' must not contain control characters",
                    field);
    }
  }
  return *value;
}

void EmbedImage(const std::string& bytes, ApiState& state, Frame* frame) {
  const ApiLimits& limits = state.deps.limits;
  // The input is judged before the server's ability to embed it, so a bad
  // image answers 400/413 on every server, with or without an embedder.
  if (bytes.empty()) throw Problem(400, "invalid-input", "the image is empty", "image");
  if (bytes.size() > limits.max_image_bytes) {
    throw Problem(413, "too-large",
                  "the image has " + std::to_string(bytes.size()) + " bytes; the limit is " +
                      std::to_string(limits.max_image_bytes),
                  "image");
  }
  ImageDecodeOptions options;
  options.max_pixels = static_cast<uint64_t>(limits.max_image_pixels);
  auto image = DecodeImage(
      std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()),
      options);
  Check(image.status(), "image");
  if (!state.deps.embedder) {
    throw Problem(503, "unavailable",
                  "this server has no image embedder; send `embedding` instead, or start it "
                  "with --embedder",
                  "image");
  }
  auto embedding = state.deps.embedder->Embed(*image);
  Check(embedding.status(), "image");
  frame->embedding = *std::move(embedding);
  auto thumb = EncodeThumbnail(*image);
  if (thumb.ok()) frame->thumbnail_jpeg = *std::move(thumb);
}

Vector Embedding(const json& j, const ApiLimits& limits) {
  if (!j.is_array() || j.empty()) {
    throw Problem(400, "invalid-input", "field 'embedding' must be a non-empty array of numbers",
                  "embedding");
  }
  if (j.size() > limits.max_embedding_dim) {
    throw Problem(413, "too-large",
                  "field 'embedding' has " + std::to_string(j.size()) + " numbers; the limit is " +
                      std::to_string(limits.max_embedding_dim),
                  "embedding");
  }
  Vector v(static_cast<Eigen::Index>(j.size()));
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number()) {
      throw Problem(
          400, "invalid-input",
          "field 'embedding' must hold numbers only (element " + std::to_string(i) + " is not)",
          "embedding");
    }
    const double x = j[i].get<double>();
    if (!std::isfinite(x) || std::abs(x) > 3.0e38) {
      throw Problem(400, "invalid-input",
                    "field 'embedding' element " + std::to_string(i) + " is not a finite number",
                    "embedding");
    }
    v[static_cast<Eigen::Index>(i)] = static_cast<float>(x);
  }
  return v;
}

// One frame from a JSON object; robot/skill/session fall back to `outer`.
// `embedding`, when given, was already taken out of the body (SplitEmbedding).
Frame FrameFromJson(const json& j, const json& outer, ApiState& state,
                    Vector* embedding = nullptr) {
  auto field = [&](const char* name) {
    auto v = OptionalString(j, name);
    return v ? v : OptionalString(outer, name);
  };
  Frame f;
  f.robot = Identifier(field("robot"), "robot", true);
  f.skill = Identifier(field("skill"), "skill", false);
  f.session = Identifier(field("session"), "session", false);
  const bool has_embedding =
      embedding != nullptr || (j.contains("embedding") && !j["embedding"].is_null());
  const bool has_image = j.contains("image") && !j["image"].is_null();
  if (has_embedding == has_image) {
    throw Problem(400, "invalid-input",
                  "send exactly one of 'embedding' (numbers) or 'image' (base64)",
                  has_embedding ? "image" : "embedding");
  }
  if (embedding != nullptr) {
    f.embedding = std::move(*embedding);
  } else if (has_embedding) {
    f.embedding = Embedding(j["embedding"], state.deps.limits);
  } else {
    auto text = OptionalString(j, "image");
    auto bytes = Base64Decode(*text);
    Check(bytes.status(), "image");
    EmbedImage(*bytes, state, &f);
  }
  if (j.contains("context")) {
    if (!j["context"].is_object()) {
      throw Problem(400, "invalid-input", "field 'context' must be an object", "context");
    }
    f.context_json = ontology::DumpJson(j["context"]);
  }
  return f;
}

Frame FrameFromQuery(const HttpRequest& request) {
  Frame f;
  f.robot = Identifier(request.Query("robot"), "robot", true);
  f.skill = Identifier(request.Query("skill"), "skill", false);
  f.session = Identifier(request.Query("session"), "session", false);
  return f;
}

}  // namespace

std::vector<Frame> DecodeFrames(const HttpRequest& request, const RequestContext& ctx,
                                ApiState& state, bool batch) {
  (void)ctx;
  const std::string type = request.Header("Content-Type");
  std::vector<Frame> frames;
  if (type.rfind("application/json", 0) == 0) {
    if (!batch) {
      if (auto split = SplitEmbedding(request.body, state.deps.limits.max_embedding_dim)) {
        frames.push_back(
            FrameFromJson(ParseJsonObject(split->rest), json::object(), state, &split->embedding));
        return frames;
      }
    }
    json body = ParseJsonObject(request);
    if (!batch) {
      frames.push_back(FrameFromJson(body, json::object(), state));
      return frames;
    }
    if (!body.contains("frames") || !body["frames"].is_array() || body["frames"].empty()) {
      throw Problem(400, "invalid-input", "field 'frames' must be a non-empty array of frames",
                    "frames");
    }
    if (body["frames"].size() > state.deps.limits.max_batch_frames) {
      throw Problem(413, "too-large",
                    "a batch holds at most " + std::to_string(state.deps.limits.max_batch_frames) +
                        " frames; split it",
                    "frames");
    }
    for (const json& f : body["frames"]) {
      if (!f.is_object()) {
        throw Problem(400, "invalid-input", "every element of 'frames' must be an object",
                      "frames");
      }
      frames.push_back(FrameFromJson(f, body, state));
    }
    return frames;
  }
  if (batch) {
    throw Problem(415, "unsupported-media-type", "a batch must be sent as application/json");
  }
  if (type.rfind("multipart/form-data", 0) == 0) {
    Frame f;
    std::optional<std::string> robot, skill, session;
    const FormPart* image = nullptr;
    for (const FormPart& p : request.form) {
      if (p.name == "image") image = &p;
      if (p.name == "robot") robot = p.content;
      if (p.name == "skill") skill = p.content;
      if (p.name == "session") session = p.content;
    }
    f.robot = Identifier(robot ? robot : request.Query("robot"), "robot", true);
    f.skill = Identifier(skill ? skill : request.Query("skill"), "skill", false);
    f.session = Identifier(session ? session : request.Query("session"), "session", false);
    if (!image) throw Problem(400, "invalid-input", "the form has no 'image' file part", "image");
    EmbedImage(image->content, state, &f);
    frames.push_back(std::move(f));
    return frames;
  }
  if (type.rfind("image/jpeg", 0) == 0 || type.rfind("image/png", 0) == 0) {
    Frame f = FrameFromQuery(request);
    EmbedImage(request.body, state, &f);
    frames.push_back(std::move(f));
    return frames;
  }
  throw Problem(415, "unsupported-media-type",
                "send application/json, multipart/form-data, image/jpeg or image/png (got '" +
                    (type.empty() ? std::string("no content type") : type) + "')");
}

}  // namespace kenning::server
