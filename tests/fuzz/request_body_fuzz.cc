// Request bodies through the decoders the handlers call, in the order they
// call them: ParseJsonObject (content type, depth limit, object check), then
// one of DecodeFrames (single and batch), StatementBody, ConceptBody,
// RelationBody or ExpectedVersion, chosen by the first input byte; the rest
// is the body (for ExpectedVersion: an If-Match header line, then the body).
// A Problem is the expected answer to bad input; any other exception leaving
// a decoder would be a 500 and ends the run as a crash.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ontology/knowledge_graph.h"
#include "server/api.h"
#include "server/frame_decoder.h"
#include "server/json_body.h"
#include "server/knowledge_body.h"
#include "server/problem.h"
#include "tests/fuzz/fuzz_check.h"

namespace kenning::fuzz {
namespace {

using server::HttpRequest;

enum Decoder : uint8_t {
  kFrame,
  kBatch,
  kStatement,
  kConcept,
  kRelation,
  kVersion,
  kDecoderCount,
};

// No embedder: an image is size-checked and decoded, then answers 503. A
// small pixel limit keeps a decoded image cheap.
server::ApiState& State() {
  static server::ApiState* state = [] {
    auto* s = new server::ApiState();
    s->deps.limits.max_image_bytes = 1 << 16;
    s->deps.limits.max_image_pixels = 1 << 16;
    s->deps.limits.max_batch_frames = 8;
    return s;
  }();
  return *state;
}

// Concepts 1 "indoor" and 2 "outdoor natural" (alias "nature").
const ontology::KnowledgeGraph& Graph() {
  static const ontology::KnowledgeGraph* graph = [] {
    auto* g = new ontology::KnowledgeGraph();
    ontology::Concept indoor;
    indoor.id = 1;
    indoor.name = "indoor";
    ontology::Concept nature;
    nature.id = 2;
    nature.name = "outdoor natural";
    nature.aliases = {"nature"};
    Require(g->AddConcept(indoor).ok() && g->AddConcept(nature).ok(), "the graph builds");
    return g;
  }();
  return *graph;
}

void CheckFrames(const std::vector<reasoning::Frame>& frames, const server::ApiLimits& limits) {
  Require(!frames.empty(), "a decoded request has a frame");
  for (const reasoning::Frame& f : frames) {
    Require(!f.robot.empty() && f.robot.size() <= 128, "robot is required and bounded");
    Require(f.embedding.size() > 0 &&
                static_cast<size_t>(f.embedding.size()) <= limits.max_embedding_dim,
            "the embedding is non-empty and bounded");
    Require(f.embedding.allFinite(), "the embedding is finite");
    Require(nlohmann::json::parse(f.context_json, nullptr, false).is_object(),
            "context_json is a JSON object");
  }
}

void Decode(Decoder decoder, const HttpRequest& request) {
  server::ApiState& state = State();
  server::RequestContext ctx{request};
  switch (decoder) {
    case kFrame:
    case kBatch:
      CheckFrames(server::DecodeFrames(request, ctx, state, decoder == kBatch), state.deps.limits);
      return;
    case kStatement: {
      ontology::StatementDraft d = server::StatementBody(server::ParseJsonObject(request));
      Require(!d.concept_text.empty(), "a statement names a concept");
      Require(!d.weight || (*d.weight >= 0 && *d.weight <= 1), "weight is in [0, 1]");
      Require(d.note.size() <= server::kMaxNote && d.skill.size() <= server::kMaxName,
              "note and skill are bounded");
      return;
    }
    case kConcept: {
      ontology::ConceptDraft d = server::ConceptBody(server::ParseJsonObject(request));
      Require(!ontology::NormalizeName(d.name).empty(), "a concept has a name");
      Require(d.aliases.size() <= 100, "aliases are bounded");
      return;
    }
    case kRelation: {
      ontology::RelationDraft d =
          server::RelationBody(server::ParseJsonObject(request), 1, Graph());
      Require(Graph().Get(d.to) != nullptr, "the target concept exists");
      return;
    }
    case kVersion: {
      nlohmann::json body = server::ParseJsonObject(request);
      Require(server::ExpectedVersion(request, &body) >= 1, "a version is positive");
      return;
    }
    default: return;
  }
}

}  // namespace
}  // namespace kenning::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace kenning;
  if (size < 1) return 0;
  const auto decoder = static_cast<fuzz::Decoder>(data[0] % fuzz::kDecoderCount);
  server::HttpRequest request;
  request.method = "POST";
  request.headers["Content-Type"] = "application/json";
  request.body.assign(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (decoder == fuzz::kVersion) {
    const size_t newline = request.body.find('\n');
    if (newline != std::string::npos) {
      request.headers["If-Match"] = request.body.substr(0, newline);
      request.body.erase(0, newline + 1);
    }
  }
  try {
    fuzz::Decode(decoder, request);
  } catch (const server::Problem& problem) {
    fuzz::Require(problem.status >= 400 && problem.status < 600, "a problem is a 4xx or 5xx");
  }
  return 0;
}
