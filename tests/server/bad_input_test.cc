// The bad-input matrix (issue 6, Robustness; issue 9, limits at and one past
// the limit): every case answers a problem+json with a stable type, a detail
// a person can act on and the field where one applies, and the server stays
// up with what it accepted before intact.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "base/base64.h"
#include "server/frame_decoder.h"
#include "server/json_body.h"
#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

using nlohmann::json;

const std::vector<std::string> kJson = {"Content-Type: application/json"};

std::vector<std::string> With(std::vector<std::string> headers, const std::string& token) {
  headers.push_back("Authorization: Bearer " + token);
  return headers;
}

std::string Png(int width, int height) {
  cv::Mat m(height, width, CV_8UC3, cv::Scalar(40, 120, 200));
  std::vector<uchar> out;
  EXPECT_TRUE(cv::imencode(".png", m, out));
  return std::string(out.begin(), out.end());
}

// `depth` levels of arrays around a number, as a "context" (an object, so
// the body nests depth + 2 levels: the body and "context").
std::string NestedContext(int depth) {
  return "{\"robot\":\"r1\",\"embedding\":[0.2,0.2],\"context\":{\"x\":" +
         std::string(static_cast<size_t>(depth), '[') + "1" +
         std::string(static_cast<size_t>(depth), ']') + "}}";
}

class BadInputTest : public ServerTest {
 protected:
  void SetUp() override {
    ServerTest::SetUp();
    if (HasFatalFailure()) return;
    HttpResult first = AssessAt(0.2f, 0.2f);
    ASSERT_EQ(first.status, 200) << first.body;
    prompt_ = first.json()["prompt"]["id"];
    before_ = client().Get(PromptPath(), token("expert")).json();
    before_.erase("assessment");
  }

  void TearDown() override {
    if (client_) {
      // Still up, and what was accepted before is as it was.
      EXPECT_EQ(client().Get("/healthz").status, 200);
      HttpResult p = client().Get(PromptPath(), token("expert"));
      EXPECT_EQ(p.status, 200);
      // The stored prompt; the assessment that raised it is remembered only
      // by the server process, and some cases restart it.
      json after = p.json();
      after.erase("assessment");
      if (!answered_) {
        EXPECT_EQ(after, before_);
      }
      json v = client().Get("/v1/audit/verify", token("auditor")).json();
      EXPECT_EQ(v["ok"], true) << v.dump();
    }
    ServerTest::TearDown();
  }

  std::string PromptPath() const { return "/v1/prompts/" + std::to_string(prompt_); }

  // The problem answer as the contract says, and the server still answering.
  static void ExpectProblem(const HttpResult& r, long status, const std::string& type,
                            const std::string& field, const std::string& what) {
    EXPECT_EQ(r.status, status) << what << ": " << r.body;
    EXPECT_EQ(r.header("content-type"), "application/problem+json") << what;
    json j = r.json();
    EXPECT_EQ(j["type"], "/problems/" + type) << what << ": " << r.body;
    EXPECT_EQ(j["status"], status) << what;
    ASSERT_TRUE(j["detail"].is_string()) << what;
    EXPECT_FALSE(j["detail"].get<std::string>().empty()) << what;
    if (field == "*") return;  // any field, or none
    if (field.empty()) {
      EXPECT_FALSE(j.contains("field")) << what << ": " << r.body;
    } else {
      EXPECT_EQ(j["field"], field) << what << ": " << r.body;
    }
  }
  void ExpectUp() { EXPECT_EQ(client().Get("/healthz").status, 200); }

  HttpResult Assess(const std::string& body) {
    return client().Request("POST", "/v1/assess", body, With(kJson, token("robot")));
  }
  HttpResult AssessJson(const json& body) { return Assess(body.dump()); }

  int64_t prompt_ = 0;
  json before_;
  bool answered_ = false;
};

TEST_F(BadInputTest, MalformedJson) {
  for (const std::string body : {"{\"robot\": \"r1\",", "not json", "", "{\"a\":1}}", "[1,2"}) {
    ExpectProblem(Assess(body), 400, "malformed-json", "", "body '" + body + "'");
    ExpectUp();
  }
  ExpectProblem(AssessJson(json::array({1, 2})), 400, "invalid-input", "", "an array body");
}

TEST_F(BadInputTest, JsonNestingAtTheLimitPassesAndOnePastIsRefused) {
  EXPECT_EQ(server::kMaxJsonDepth, 64);
  HttpResult at = Assess(NestedContext(server::kMaxJsonDepth - 2));
  EXPECT_EQ(at.status, 200) << at.body;
  ExpectProblem(Assess(NestedContext(server::kMaxJsonDepth - 1)), 400, "malformed-json", "",
                "65 levels");
  ExpectProblem(Assess(NestedContext(100000)), 400, "malformed-json", "", "100000 levels");
  ExpectUp();
}

TEST_F(BadInputTest, WrongTypes) {
  ExpectProblem(AssessJson({{"robot", 5}, {"embedding", {0.2, 0.2}}}), 400, "invalid-input",
                "robot", "robot as a number");
  ExpectProblem(AssessJson({{"robot", "r1"}, {"embedding", "0.2,0.2"}}), 400, "invalid-input",
                "embedding", "embedding as a string");
  ExpectProblem(AssessJson({{"robot", "r1"}, {"embedding", {0.2, "x"}}}), 400, "invalid-input",
                "embedding", "a string in the embedding");
  ExpectProblem(AssessJson({{"robot", "r1"}, {"image", 12}}), 400, "invalid-input", "image",
                "image as a number");
  ExpectProblem(AssessJson({{"robot", "r1"}, {"embedding", {0.2, 0.2}}, {"context", 3}}), 400,
                "invalid-input", "context", "context as a number");
  ExpectProblem(client().Post(PromptPath() + "/answer", {{"competent", "yes"}}, token("expert")),
                400, "invalid-input", "competent", "competent as a string");
  ExpectProblem(client().Post(PromptPath() + "/answer", {{"competent", true}, {"comment", 1}},
                              token("expert")),
                400, "invalid-input", "comment", "comment as a number");
  ExpectProblem(
      client().Post("/v1/assess/batch", {{"robot", "r1"}, {"frames", {1, 2}}}, token("robot")), 400,
      "invalid-input", "frames", "frames of numbers");
  ExpectProblem(client().Get("/v1/prompts?limit=many", token("expert")), 400, "invalid-input",
                "limit", "a query integer");
  ExpectUp();
}

TEST_F(BadInputTest, MissingFields) {
  ExpectProblem(AssessJson({{"embedding", {0.2, 0.2}}}), 400, "invalid-input", "robot", "no robot");
  ExpectProblem(AssessJson({{"robot", "r1"}}), 400, "invalid-input", "embedding",
                "neither embedding nor image");
  ExpectProblem(AssessJson({{"robot", "r1"}, {"embedding", {0.2, 0.2}}, {"image", "AAAA"}}), 400,
                "invalid-input", "image", "both embedding and image");
  ExpectProblem(AssessJson({{"robot", "r1"}, {"embedding", json::array()}}), 400, "invalid-input",
                "embedding", "an empty embedding");
  ExpectProblem(client().Post(PromptPath() + "/answer", json::object(), token("expert")), 400,
                "invalid-input", "competent", "no competent");
  ExpectProblem(client().Post("/v1/assess/batch", {{"robot", "r1"}}, token("robot")), 400,
                "invalid-input", "frames", "no frames");
  ExpectUp();
}

TEST_F(BadInputTest, EmbeddingOfTheWrongDimension) {
  for (const json& e : {json{0.2}, json{0.2, 0.2, 0.2}}) {
    ExpectProblem(AssessJson({{"robot", "r1"}, {"embedding", e}}), 400, "invalid-input",
                  "embedding", std::to_string(e.size()) + " numbers");
  }
  ExpectUp();
}

TEST_F(BadInputTest, EmbeddingDimensionAtTheLimitPassesAndOnePastIsRefused) {
  server::ApiLimits limits;
  limits.max_embedding_dim = 2;
  StartServer(limits);
  EXPECT_EQ(AssessAt(0.3f, 0.2f).status, 200);
  ExpectProblem(AssessJson({{"robot", "r1"}, {"embedding", {0.2, 0.2, 0.2}}}), 413, "too-large",
                "embedding", "3 numbers over a limit of 2");
}

TEST_F(BadInputTest, BatchSizeAtTheLimitPassesAndOnePastIsRefused) {
  server::ApiLimits limits;
  limits.max_batch_frames = 2;
  StartServer(limits);
  json frame = {{"embedding", {0.2, 0.2}}};
  EXPECT_EQ(
      client()
          .Post("/v1/assess/batch", {{"robot", "r1"}, {"frames", {frame, frame}}}, token("robot"))
          .status,
      200);
  ExpectProblem(client().Post("/v1/assess/batch",
                              {{"robot", "r1"}, {"frames", {frame, frame, frame}}}, token("robot")),
                413, "too-large", "frames", "3 frames over a limit of 2");
}

TEST_F(BadInputTest, ContextAtTheLimitPassesAndOnePastIsRefused) {
  EXPECT_EQ(server::kMaxContextBytes, 4096u);
  // {"x":"aaa..."} is 8 bytes of JSON around the string.
  auto frame = [](size_t bytes) {
    return json{{"robot", "r1"},
                {"embedding", {0.3, 0.2}},
                {"context", {{"x", std::string(bytes - 8, 'a')}}}};
  };
  EXPECT_EQ(AssessJson(frame(4096)).status, 200);
  ExpectProblem(AssessJson(frame(4097)), 400, "invalid-input", "context", "4097 bytes of context");
  ExpectUp();
}

TEST_F(BadInputTest, SkillNames) {
  ExpectProblem(AssessJson({{"robot", "r1"}, {"skill", "NoSuchSkill"}, {"embedding", {0.3, 0.2}}}),
                404, "not-found", "skill", "a capitalised skill nobody created");
  ExpectProblem(
      AssessJson({{"robot", "r1"}, {"skill", std::string(129, 'S')}, {"embedding", {0.3, 0.2}}}),
      400, "invalid-input", "skill", "a skill name of 129 bytes");
  ExpectProblem(client().Post("/v1/skills", {{"name", "  "}}, token("expert")), 400,
                "invalid-input", "name", "a blank skill name");
  ExpectUp();
}

TEST_F(BadInputTest, NonFiniteNumbers) {
  // JSON has no NaN or Infinity; 1e999 overflows a double.
  for (const std::string number : {"1e999", "-1e999", "NaN", "Infinity"}) {
    ExpectProblem(Assess("{\"robot\":\"r1\",\"embedding\":[" + number + ",0.2]}"), 400,
                  "malformed-json", "", number);
  }
  // Finite as a double, but not as the float the embedding is stored in.
  ExpectProblem(Assess("{\"robot\":\"r1\",\"embedding\":[1e300,0.2]}"), 400, "invalid-input",
                "embedding", "1e300");
  ExpectUp();
}

TEST_F(BadInputTest, EmptyOrUndecodableImage) {
  ExpectProblem(AssessJson({{"robot", "r1"}, {"image", ""}}), 400, "invalid-input", "image",
                "an empty image");
  ExpectProblem(AssessJson({{"robot", "r1"}, {"image", "%%% not base64 %%%"}}), 400,
                "invalid-input", "image", "not base64");
  ExpectProblem(AssessJson({{"robot", "r1"}, {"image", Base64Encode("garbage, not a picture")}}),
                400, "invalid-input", "image", "base64 of garbage");
  std::string truncated = Png(64, 48).substr(0, 60);
  ExpectProblem(AssessJson({{"robot", "r1"}, {"image", Base64Encode(truncated)}}), 400,
                "invalid-input", "image", "a truncated PNG");
  ExpectProblem(client().Request("POST", "/v1/assess?robot=r1", "",
                                 With({"Content-Type: image/png"}, token("robot"))),
                400, "invalid-input", "image", "an empty raw body");
  ExpectProblem(client().Request("POST", "/v1/assess?robot=r1", "GIF89a....",
                                 With({"Content-Type: image/jpeg"}, token("robot"))),
                400, "invalid-input", "image", "a raw body that is no JPEG");
  // A good image reaches the embedder, which this server does not have.
  ExpectProblem(AssessJson({{"robot", "r1"}, {"image", Base64Encode(Png(64, 48))}}), 503,
                "unavailable", "image", "no embedder");
  ExpectUp();
}

TEST_F(BadInputTest, ImageBytesAndPixelsAtTheLimitPassAndOnePastIsRefused) {
  const std::string png = Png(40, 25);
  server::ApiLimits limits;
  limits.max_image_bytes = png.size();
  limits.max_image_pixels = 40 * 25;
  StartServer(limits);
  // At both limits the image is accepted as input (and then needs the embedder).
  ExpectProblem(AssessJson({{"robot", "r1"}, {"image", Base64Encode(png)}}), 503, "unavailable",
                "image", "at the limits");
  ExpectProblem(AssessJson({{"robot", "r1"}, {"image", Base64Encode(png + "x")}}), 413, "too-large",
                "image", "one byte over");
  limits.max_image_bytes = 1 << 20;
  StartServer(limits);
  ExpectProblem(AssessJson({{"robot", "r1"}, {"image", Base64Encode(Png(40, 26))}}), 413,
                "too-large", "image", "one row of pixels over");
  ExpectProblem(client().Request("POST", "/v1/assess?robot=r1", Png(41, 25),
                                 With({"Content-Type: image/png"}, token("robot"))),
                413, "too-large", "image", "a raw body one column over");
}

TEST_F(BadInputTest, BodyAtTheLimitPassesAndOnePastIsRefused) {
  const std::string body = "{\"robot\":\"r1\",\"embedding\":[0.3,0.2]}";
  server::HttpLimits http;
  http.max_body_bytes = body.size();
  StartServer({}, http);
  EXPECT_EQ(Assess(body).status, 200);
  ExpectProblem(Assess(body + " "), 413, "too-large", "", "one byte over");
  ExpectProblem(Assess(std::string(1 << 20, ' ')), 413, "too-large", "", "a megabyte");
}

TEST_F(BadInputTest, UnsupportedContentType) {
  for (const std::string type : {"text/plain", "application/xml", ""}) {
    std::vector<std::string> h = {"Content-Type: " + type};
    if (type.empty()) h.clear();
    ExpectProblem(client().Request("POST", "/v1/assess", "{}", With(h, token("robot"))), 415,
                  "unsupported-media-type", "", "assess as '" + type + "'");
    ExpectProblem(client().Request("POST", PromptPath() + "/answer", "{\"competent\":true}",
                                   With(h, token("expert"))),
                  415, "unsupported-media-type", "", "answer as '" + type + "'");
  }
  ExpectProblem(client().Request("POST", "/v1/assess/batch", "x",
                                 With({"Content-Type: image/png"}, token("robot"))),
                415, "unsupported-media-type", "", "a batch as an image");
  ExpectUp();
}

TEST_F(BadInputTest, UnknownRoute) {
  for (const std::string path : {"/v1/nothing", "/v1/prompts/1/nothing", "/v2/assess"}) {
    ExpectProblem(client().Get(path, token("admin")), 404, "not-found", "", path);
  }
  ExpectUp();
}

TEST_F(BadInputTest, WrongMethodListsTheAllowedOnes) {
  HttpResult r = client().Delete("/v1/assess", token("robot"));
  ExpectProblem(r, 405, "method-not-allowed", "", "DELETE /v1/assess");
  EXPECT_EQ(r.header("allow"), "POST");
  HttpResult tokens = client().Put("/v1/tokens", json::object(), token("admin"));
  ExpectProblem(tokens, 405, "method-not-allowed", "", "PUT /v1/tokens");
  EXPECT_NE(tokens.header("allow").find("GET"), std::string::npos);
  EXPECT_NE(tokens.header("allow").find("POST"), std::string::npos);
  ExpectUp();
}

TEST_F(BadInputTest, UnknownPrompt) {
  ExpectProblem(client().Get("/v1/prompts/999999", token("expert")), 404, "not-found", "",
                "an unknown id");
  ExpectProblem(client().Post("/v1/prompts/999999/answer", {{"competent", true}}, token("expert")),
                404, "not-found", "", "answering an unknown id");
  ExpectProblem(client().Get("/v1/prompts/abc", token("expert")), 404, "not-found", "id",
                "a non-numeric id");
  ExpectUp();
}

TEST_F(BadInputTest, AnsweredPrompt) {
  answered_ = true;
  const std::string path = PromptPath() + "/answer";
  ASSERT_EQ(client().Post(path, {{"competent", true}}, token("expert")).status, 200);
  ExpectProblem(client().Post(path, {{"competent", false}}, token("expert")), 409, "conflict", "",
                "a second answer");
  json p = client().Get(PromptPath(), token("expert")).json();
  EXPECT_EQ(p["answer"]["competent"], true);  // the first answer stands
  ExpectUp();
}

TEST_F(BadInputTest, StaleVersion) {
  HttpResult created =
      client().Post("/v1/statements", {{"text", "not competent in nature"}}, token("expert"));
  ASSERT_EQ(created.status, 201) << created.body;
  const json s = created.json();
  const std::string path = "/v1/statements/" + std::to_string(s["id"].get<int64_t>());
  const int64_t v = s["version"];
  HttpResult updated =
      client().Put(path, {{"text", "not competent in woods"}, {"version", v}}, token("expert"));
  ASSERT_EQ(updated.status, 200) << updated.body;
  HttpResult stale =
      client().Put(path, {{"text", "competent in nature"}, {"version", v}}, token("expert"));
  ExpectProblem(stale, 409, "stale-version", "*", "a PUT with the old version");
  EXPECT_EQ(stale.json()["current"]["version"], updated.json()["version"]);
  EXPECT_EQ(stale.json()["current"]["concept"], "woods");
  HttpResult stale_delete =
      client().Delete(path + "?version=" + std::to_string(v), token("expert"));
  ExpectProblem(stale_delete, 409, "stale-version", "*", "a DELETE with the old version");
  // The stored statement is the accepted update.
  EXPECT_EQ(client().Get(path, token("expert")).json()["concept"], "woods");
  ExpectUp();
}

TEST_F(BadInputTest, UnparseableStatement) {
  HttpResult r =
      client().Post("/v1/statements", {{"text", "the robot likes cheese"}}, token("expert"));
  ExpectProblem(r, 422, "unparseable-statement", "text", "an unparseable text");
  EXPECT_TRUE(r.json()["accepted_forms"].is_array()) << r.body;
  EXPECT_FALSE(r.json()["accepted_forms"].empty());
  ExpectProblem(client().Post("/v1/statements/parse", {{"text", "blah"}}, token("expert")), 422,
                "unparseable-statement", "text", "parse of an unparseable text");
  EXPECT_EQ(client().Get("/v1/statements", token("expert")).json()["statements"].size(), 0u);
  ExpectUp();
}

}  // namespace
}  // namespace kenning::testing
