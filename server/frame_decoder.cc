#include "server/frame_decoder.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <optional>
#include <span>
#include <string_view>
#include <thread>

#include "base/base64.h"
#include "base/cores.h"
#include "ontology/concept.h"
#include "ontology/json_mapping.h"
#include "ontology/skill.h"
#include "server/embedding_json.h"
#include "server/json_body.h"
#include "server/problem.h"
#include "vision/image_decoder.h"
#include "vision/thumbnail.h"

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

// The skill by ontology::SkillName's rule; "" (the default skill) when the
// field is absent or blank.
std::string SkillField(const std::optional<std::string>& value) {
  const std::string text = Identifier(value, "skill", false);
  if (ontology::NormalizeName(text).empty()) return "";
  auto name = ontology::SkillName(text);
  if (!name.ok()) {
    throw Problem(400, "invalid-input", "field 'skill': " + name.status().message(), "skill");
  }
  return *std::move(name);
}

// A frame as read from the request, its image (if any) not decoded yet.
struct PendingFrame {
  reasoning::Frame frame;
  std::optional<std::string_view> image;  // a view into the request or its parsed body
  bool base64 = false;                    // `image` is base64 text (JSON bodies)
};

// Decoding and embedding are the costliest work a request asks for, so they
// take a slot of the assessment gate, as an assessment does.
void EmbedImage(std::string_view bytes, ApiState& state, reasoning::Frame* frame) {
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
  std::optional<FifoGate::Pass> pass;
  if (state.assess_gate) pass.emplace(*state.assess_gate);
  vision::ImageDecodeOptions options;
  options.max_pixels = static_cast<uint64_t>(limits.max_image_pixels);
  auto image = vision::DecodeImage(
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
  frame->thumbnail = [thumb = vision::LazyThumbnail::Of(bytes, *image)] { return thumb->Jpeg(); };
}

search::Vector Embedding(const json& j, const ApiLimits& limits) {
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
  search::Vector v(static_cast<Eigen::Index>(j.size()));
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
// The image, if any, stays a view into `j`.
PendingFrame FrameFromJson(const json& j, const json& outer, const ApiLimits& limits,
                           search::Vector* embedding = nullptr) {
  auto field = [&](const char* name) {
    auto v = OptionalString(j, name);
    return v ? v : OptionalString(outer, name);
  };
  PendingFrame p;
  reasoning::Frame& f = p.frame;
  f.robot = Identifier(field("robot"), "robot", true);
  f.skill = SkillField(field("skill"));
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
    f.embedding = Embedding(j["embedding"], limits);
  } else {
    const json& image = j.at("image");
    if (!image.is_string()) (void)OptionalString(j, "image");  // throws: must be a string
    p.image = image.get_ref<const std::string&>();
    p.base64 = true;
  }
  if (j.contains("context")) {
    if (!j["context"].is_object()) {
      throw Problem(400, "invalid-input", "field 'context' must be an object", "context");
    }
    f.context_json = ontology::DumpJson(j["context"]);
    if (f.context_json.size() > kMaxContextBytes) {
      throw Problem(400, "invalid-input",
                    "field 'context' has " + std::to_string(f.context_json.size()) +
                        " bytes of JSON; the limit is " + std::to_string(kMaxContextBytes) +
                        " (it is stored with every prompt: send identifiers, not data)",
                    "context");
    }
  }
  return p;
}

PendingFrame FrameFromFields(const std::optional<std::string>& robot,
                             const std::optional<std::string>& skill,
                             const std::optional<std::string>& session, std::string_view image) {
  PendingFrame p;
  p.frame.robot = Identifier(robot, "robot", true);
  p.frame.skill = SkillField(skill);
  p.frame.session = Identifier(session, "session", false);
  p.image = image;
  return p;
}

// The frames of the request with their images not decoded; `body` keeps the
// parsed JSON body the images are views into.
std::vector<PendingFrame> ReadFrames(const HttpRequest& request, const ApiLimits& limits,
                                     bool batch, json* body) {
  const std::string type = request.Header("Content-Type");
  std::vector<PendingFrame> frames;
  if (type.rfind("application/json", 0) == 0) {
    if (!batch) {
      if (auto split = SplitEmbedding(request.body, limits.max_embedding_dim)) {
        frames.push_back(
            FrameFromJson(ParseJsonObject(split->rest), json::object(), limits, &split->embedding));
        return frames;
      }
    }
    *body = ParseJsonObject(request);
    if (!batch) {
      frames.push_back(FrameFromJson(*body, json::object(), limits));
      return frames;
    }
    static const json kNone;
    // A reference into *body: the frames' images are views into it.
    const json& list = body->contains("frames") ? (*body)["frames"] : kNone;
    if (!list.is_array() || list.empty()) {
      throw Problem(400, "invalid-input", "field 'frames' must be a non-empty array of frames",
                    "frames");
    }
    if (list.size() > limits.max_batch_frames) {
      throw Problem(
          413, "too-large",
          "a batch holds at most " + std::to_string(limits.max_batch_frames) + " frames; split it",
          "frames");
    }
    for (const json& f : list) {
      if (!f.is_object()) {
        throw Problem(400, "invalid-input", "every element of 'frames' must be an object",
                      "frames");
      }
      frames.push_back(FrameFromJson(f, *body, limits));
    }
    return frames;
  }
  if (batch) {
    throw Problem(415, "unsupported-media-type", "a batch must be sent as application/json");
  }
  if (type.rfind("multipart/form-data", 0) == 0) {
    std::optional<std::string> robot, skill, session;
    const FormPart* image = nullptr;
    for (const FormPart& p : request.form) {
      if (p.name == "image") image = &p;
      if (p.name == "robot") robot = p.content;
      if (p.name == "skill") skill = p.content;
      if (p.name == "session") session = p.content;
    }
    PendingFrame f = FrameFromFields(robot ? robot : request.Query("robot"),
                                     skill ? skill : request.Query("skill"),
                                     session ? session : request.Query("session"), "");
    if (!image) throw Problem(400, "invalid-input", "the form has no 'image' file part", "image");
    f.image = image->content;
    frames.push_back(std::move(f));
    return frames;
  }
  if (type.rfind("image/jpeg", 0) == 0 || type.rfind("image/png", 0) == 0) {
    frames.push_back(FrameFromFields(request.Query("robot"), request.Query("skill"),
                                     request.Query("session"), request.body));
    return frames;
  }
  throw Problem(415, "unsupported-media-type",
                "send application/json, multipart/form-data, image/jpeg or image/png (got '" +
                    (type.empty() ? std::string("no content type") : type) + "')");
}

}  // namespace

Problem InBatch(size_t index, Problem problem) {
  const std::string at = "frames[" + std::to_string(index) + "]";
  problem.field = problem.field.empty() ? at : at + "." + problem.field;
  problem.detail = "frame " + std::to_string(index) + ": " + problem.detail +
                   "; no frame of this batch was assessed";
  return problem;
}

std::vector<reasoning::Frame> DecodeFrames(const HttpRequest& request, const RequestContext& ctx,
                                           ApiState& state, bool batch,
                                           const FrameAdmission& admit) {
  (void)ctx;
  json body;
  std::vector<PendingFrame> pending = ReadFrames(request, state.deps.limits, batch, &body);
  if (admit) {
    for (size_t i = 0; i < pending.size(); ++i) {
      admit(pending[i].frame, batch ? "frames[" + std::to_string(i) + "]." : "");
    }
  }
  // Each image is embedded on one core, so a batch's images are spread over
  // up to one worker a core; the assessment gate still bounds how many run
  // at once across all requests. Images are taken in frame order, so once one
  // fails every earlier one has been taken: the rest are left, and the first
  // failure by frame order is thrown (in a batch, naming its frame), as if
  // the images had been embedded one after another.
  std::vector<size_t> images;
  for (size_t i = 0; i < pending.size(); ++i) {
    if (pending[i].image) images.push_back(i);
  }
  std::vector<std::exception_ptr> failed(pending.size());
  std::atomic<size_t> next{0};
  std::atomic<bool> failing{false};
  const auto work = [&] {
    for (size_t k; !failing && (k = next.fetch_add(1)) < images.size();) {
      PendingFrame& p = pending[images[k]];
      try {
        if (p.base64) {
          auto bytes = Base64Decode(*p.image);
          Check(bytes.status(), "image");
          EmbedImage(*bytes, state, &p.frame);
        } else {
          EmbedImage(*p.image, state, &p.frame);
        }
      } catch (...) {
        failed[images[k]] = std::current_exception();
        failing = true;
      }
    }
  };
  const size_t workers = std::min<size_t>(images.size(), static_cast<size_t>(Cores()));
  std::vector<std::thread> helpers;
  for (size_t w = 1; w < workers; ++w) helpers.emplace_back(work);
  work();
  for (std::thread& t : helpers) t.join();
  for (size_t i = 0; i < failed.size(); ++i) {
    if (!failed[i]) continue;
    try {
      std::rethrow_exception(failed[i]);
    } catch (Problem& p) {
      if (batch) throw InBatch(i, std::move(p));
      throw;
    }
  }
  std::vector<reasoning::Frame> frames;
  frames.reserve(pending.size());
  for (PendingFrame& p : pending) frames.push_back(std::move(p.frame));
  return frames;
}

}  // namespace kenning::server
