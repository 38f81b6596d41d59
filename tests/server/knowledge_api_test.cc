// Statements, concepts, relations, environments and skills over HTTP in the
// toy world (tests/server/server_fixture.h).
#include <gtest/gtest.h>

#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

using nlohmann::json;

std::string Path(const std::string& base, int64_t id, const std::string& rest = "") {
  return base + "/" + std::to_string(id) + rest;
}

// Events of `type` published so far, their data parsed.
std::vector<json> EventsOf(server::Api& api, const std::string& type) {
  std::vector<json> out;
  for (const server::Event& e : api.state().events.WaitAfter(0, std::chrono::milliseconds(0))) {
    if (e.type == type) out.push_back(json::parse(e.data_json));
  }
  return out;
}

TEST_F(ServerTest, CreatesStatementsFromTextAndFromFields) {
  HttpResult by_text =
      client().Post("/v1/statements", {{"text", "not competent in nature"}}, token("expert"));
  ASSERT_EQ(by_text.status, 201) << by_text.body;
  json a = by_text.json();
  EXPECT_EQ(a["text"], "not competent in nature");
  EXPECT_EQ(a["polarity"], "not_competent");
  EXPECT_EQ(a["concept"], "nature");
  EXPECT_EQ(a["skill"], "default");
  EXPECT_EQ(a["version"], 1);
  EXPECT_EQ(a["author"], "alice");
  EXPECT_EQ(a["updated_by"], "alice");
  EXPECT_TRUE(a["weight"].is_null());
  EXPECT_EQ(by_text.header("etag"), "\"1\"");

  HttpResult by_fields = client().Post("/v1/statements",
                                       {{"polarity", "competent"},
                                        {"concept", "Lab"},
                                        {"skill", "person detection"},
                                        {"weight", 0.5},
                                        {"note", "bright"}},
                                       token("expert"));
  ASSERT_EQ(by_fields.status, 201) << by_fields.body;
  json b = by_fields.json();
  EXPECT_EQ(b["concept"], "lab");  // normalised by the store
  EXPECT_EQ(b["text"], "competent in lab");
  EXPECT_EQ(b["skill"], "person detection");
  EXPECT_EQ(b["weight"], 0.5);
  EXPECT_EQ(b["note"], "bright");
  EXPECT_NE(b["id"], a["id"]);

  HttpResult all = client().Get("/v1/statements", token("expert"));
  ASSERT_EQ(all.status, 200) << all.body;
  EXPECT_EQ(all.json()["statements"].size(), 2u);
  json one = client().Get("/v1/statements?skill=person%20detection", token("auditor")).json();
  ASSERT_EQ(one["statements"].size(), 1u);
  EXPECT_EQ(one["statements"][0]["id"], b["id"]);
  HttpResult read = client().Get(Path("/v1/statements", a["id"]), token("auditor"));
  ASSERT_EQ(read.status, 200) << read.body;
  EXPECT_EQ(read.json(), a);

  std::vector<json> events = EventsOf(*api_, "statement.changed");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0]["action"], "created");
  EXPECT_EQ(events[0]["statement"], a);
}

TEST_F(ServerTest, UnparseableStatementIs422WithTheAcceptedForms) {
  HttpResult r = client().Post("/v1/statements", {{"text", "robots like trees"}}, token("expert"));
  ASSERT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(r.header("content-type"), "application/problem+json");
  json p = r.json();
  EXPECT_EQ(p["type"], "/problems/unparseable-statement");
  EXPECT_EQ(p["field"], "text");
  EXPECT_NE(p["detail"].get<std::string>().find("robots like trees"), std::string::npos);
  // The four forms of ontology/statement_parser.h, without the examples.
  ASSERT_EQ(p["accepted_forms"].size(), 4u) << p.dump();
  EXPECT_NE(p["accepted_forms"][0].get<std::string>().find("competent"), std::string::npos);
  EXPECT_EQ(client().Get("/v1/statements", token("expert")).json()["statements"].size(), 0u);

  HttpResult parse =
      client().Post("/v1/statements/parse", {{"text", "my cat sleeps"}}, token("expert"));
  EXPECT_EQ(parse.status, 422);
  EXPECT_EQ(parse.json()["accepted_forms"].size(), 4u);
}

TEST_F(ServerTest, ParseNamesPolarityConceptAndSkill) {
  HttpResult r = client().Post("/v1/statements/parse",
                               {{"text", "cannot detect people in forests"}}, token("expert"));
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(
      r.json(),
      json({{"polarity", "not_competent"}, {"concept", "forests"}, {"skill", "person detection"}}));
  json plain =
      client()
          .Post("/v1/statements/parse", {{"text", "competent in corridors"}}, token("expert"))
          .json();
  EXPECT_EQ(plain["skill"], "default");
  EXPECT_EQ(plain["polarity"], "competent");
}

TEST_F(ServerTest, StalePutIs409WithTheCurrentStatement) {
  json s = client()
               .Post("/v1/statements", {{"text", "not competent in nature"}}, token("expert"))
               .json();
  const std::string path = Path("/v1/statements", s["id"]);
  HttpResult put =
      client().Put(path, {{"text", "competent in nature"}, {"version", 1}}, token("expert"));
  ASSERT_EQ(put.status, 200) << put.body;
  EXPECT_EQ(put.json()["version"], 2);
  EXPECT_EQ(put.json()["polarity"], "competent");
  EXPECT_EQ(put.json()["text"], "competent in nature");

  // Someone else still holds version 1.
  HttpResult stale =
      client().Put(path, {{"text", "not competent in woods"}, {"version", 1}}, token("expert"));
  ASSERT_EQ(stale.status, 409) << stale.body;
  json p = stale.json();
  EXPECT_EQ(p["type"], "/problems/stale-version");
  EXPECT_EQ(p["current"]["version"], 2);
  EXPECT_EQ(p["current"]["polarity"], "competent");
  EXPECT_EQ(p["current"]["text"], "competent in nature");
  EXPECT_EQ(client().Get(path, token("expert")).json()["version"], 2);

  // If-Match carries the version as well.
  HttpResult matched = client().Request(
      "PUT", path, json({{"polarity", "not_competent"}, {"concept", "woods"}}).dump(),
      {"Authorization: Bearer " + token("expert"), "Content-Type: application/json",
       "If-Match: \"2\""});
  ASSERT_EQ(matched.status, 200) << matched.body;
  EXPECT_EQ(matched.json()["version"], 3);
  EXPECT_EQ(matched.json()["concept"], "woods");
  EXPECT_EQ(matched.json()["text"], "not competent in woods");
}

TEST_F(ServerTest, PutWithoutAVersionIs428) {
  json s = client()
               .Post("/v1/statements", {{"text", "not competent in nature"}}, token("expert"))
               .json();
  HttpResult r = client().Put(Path("/v1/statements", s["id"]), {{"text", "competent in nature"}},
                              token("expert"));
  ASSERT_EQ(r.status, 428) << r.body;
  EXPECT_EQ(r.json()["type"], "/problems/precondition-required");
  EXPECT_EQ(client().Get(Path("/v1/statements", s["id"]), token("expert")).json()["version"], 1);
  EXPECT_EQ(client()
                .Put("/v1/statements/99", {{"text", "competent in nature"}, {"version", 1}},
                     token("expert"))
                .status,
            404);
}

TEST_F(ServerTest, DeleteNeedsTheVersionAndAnswersTheDeletedStatement) {
  json s = client()
               .Post("/v1/statements", {{"text", "not competent in nature"}}, token("expert"))
               .json();
  const std::string path = Path("/v1/statements", s["id"]);
  EXPECT_EQ(client().Delete(path, token("expert")).status, 428);
  HttpResult stale = client().Delete(path + "?version=7", token("expert"));
  EXPECT_EQ(stale.status, 409);
  EXPECT_EQ(stale.json()["current"]["version"], 1);
  HttpResult r = client().Delete(path + "?version=1", token("expert"));
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["id"], s["id"]);
  EXPECT_EQ(r.json()["version"], 2);
  EXPECT_EQ(r.json()["deleted"], true);
  EXPECT_EQ(client().Get("/v1/statements", token("expert")).json()["statements"].size(), 0u);
  // Deleted is final: editing it is a conflict.
  EXPECT_EQ(client().Delete(path + "?version=2", token("expert")).json()["type"],
            "/problems/conflict");
  std::vector<json> events = EventsOf(*api_, "statement.changed");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1]["action"], "deleted");
}

TEST_F(ServerTest, PreviewOfNatureRanksTheForestFirst) {
  HttpResult r = client().Post("/v1/statements/preview", {{"text", "not competent in nature"}},
                               token("expert"));
  ASSERT_EQ(r.status, 200) << r.body;
  json j = r.json();
  EXPECT_EQ(j["statement"],
            json({{"polarity", "not_competent"}, {"concept", "nature"}, {"skill", "default"}}));
  json envs = j["environments"];
  ASSERT_EQ(envs.size(), 3u);
  // Cosine with nature (0.9, 0, 0.1), |nature| = sqrt(0.82): forest (1, 0, 0)
  // 0.9 / 0.9055 = 0.9939; kitchen (0, 0.8, 0.6) 0.06 / 0.9055 = 0.0663;
  // office (0, 1, 0) 0. Standardised over the three (mean 0.3534, sd
  // 0.4537): z = 1.4117, -0.6328, -0.7789; the default method's calibration
  // q = σ(0.928 z − 0.064 s − 1.768) = 0.3725, 0.0863, 0.0765. A preview
  // takes a frame entirely in the environment, so p = semantic.
  EXPECT_EQ(envs[0]["environment"], "forest");
  EXPECT_NEAR(envs[0]["p"].get<double>(), 0.3725, 1e-3);
  EXPECT_EQ(envs[1]["environment"], "kitchen");
  EXPECT_NEAR(envs[1]["p"].get<double>(), 0.0863, 1e-3);
  EXPECT_EQ(envs[2]["environment"], "office");
  EXPECT_NEAR(envs[2]["p"].get<double>(), 0.0765, 1e-3);
  for (const json& e : envs) {
    EXPECT_EQ(e["visual"], 1.0);
    EXPECT_EQ(e["p"], e["semantic"]);
    EXPECT_EQ(e["path"], "");
    EXPECT_EQ(e["images"], 4);
  }
  // The 4 forest images, each seen against the other 11 (its 3 neighbours
  // at 0.5, the other clusters 6 away), are all forest: p ≈ 0.3725 ≥ 0.3.
  EXPECT_EQ(envs[0]["acted_on"], 4);
  EXPECT_EQ(envs[1]["acted_on"], 0);
  EXPECT_EQ(envs[2]["acted_on"], 0);
  EXPECT_EQ(j["acted_on"], 4);
  EXPECT_EQ(j["images"], 12);
  EXPECT_EQ(j["action"], "request_assistance");
  EXPECT_NEAR(j["threshold"].get<double>(), 0.3, 1e-12);
  EXPECT_TRUE(j["warnings"].empty());
  // Nothing was saved.
  EXPECT_EQ(client().Get("/v1/statements", token("expert")).json()["statements"].size(), 0u);
  // The structured form previews the same.
  json fields = client()
                    .Post("/v1/statements/preview",
                          {{"polarity", "not_competent"}, {"concept", "nature"}}, token("expert"))
                    .json();
  EXPECT_EQ(fields["environments"][0]["environment"], "forest");
  // Neither the word vectors nor the graph know "zzyzx".
  HttpResult unknown = client().Post("/v1/statements/preview", {{"text", "not competent in zzyzx"}},
                                     token("expert"));
  EXPECT_EQ(unknown.status, 400) << unknown.body;
  EXPECT_EQ(unknown.json()["field"], "text");
}

// "lab" (0.1, 0.9, 0.2) is near office (cosine 0.97) and kitchen (0.91)
// alike, so neither stands out: q = 0.2499, 0.2231, 0.0438 (as above), all
// below the threshold 0.3, and no reference image would be acted on.
TEST_F(ServerTest, PreviewWarnsWhenAStatementWouldActOnNothing) {
  HttpResult r =
      client().Post("/v1/statements/preview", {{"text", "not competent in lab"}}, token("expert"));
  ASSERT_EQ(r.status, 200) << r.body;
  json j = r.json();
  EXPECT_EQ(j["acted_on"], 0);
  for (const json& e : j["environments"]) EXPECT_EQ(e["acted_on"], 0) << e.dump();
  ASSERT_EQ(j["warnings"].size(), 1u);
  const std::string warning = j["warnings"][0];
  EXPECT_NE(warning.find("none of the 12 reference images"), std::string::npos) << warning;
  EXPECT_NE(warning.find("request_assistance"), std::string::npos) << warning;
  // Once the graph places the kitchen under "lab", its images are acted on.
  ASSERT_EQ(client().Post("/v1/concepts", {{"name", "lab"}}, token("expert")).status, 201);
  ASSERT_EQ(client().Post("/v1/concepts", {{"name", "kitchen"}}, token("expert")).status, 201);
  json concepts = client().Get("/v1/concepts", token("expert")).json()["concepts"];
  int64_t kitchen = 0;
  for (const json& c : concepts) {
    if (c["name"] == "kitchen") kitchen = c["id"];
  }
  ASSERT_EQ(client()
                .Post("/v1/concepts/" + std::to_string(kitchen) + "/relations",
                      {{"type", "is_a"}, {"to", "lab"}}, token("expert"))
                .status,
            201);
  json after =
      client()
          .Post("/v1/statements/preview", {{"text", "not competent in lab"}}, token("expert"))
          .json();
  EXPECT_EQ(after["acted_on"], 4);
  EXPECT_TRUE(after["warnings"].empty());
  EXPECT_EQ(after["environments"][0]["environment"], "kitchen");
  EXPECT_EQ(after["environments"][0]["acted_on"], 4);
}

TEST_F(ServerTest, PostedStatementSendsForestFramesToAssistance) {
  ASSERT_EQ(client()
                .Post("/v1/statements", {{"text", "not competent in nature"}}, token("expert"))
                .status,
            201);
  json forest = AssessAt(6.2f, 0.2f).json();
  EXPECT_EQ(forest["action"], "request_assistance") << forest.dump();
  EXPECT_EQ(forest["expert"]["explanation"]["environment"], "forest");
  EXPECT_EQ(forest["expert"]["explanation"]["statement"], "not competent in nature");
}

TEST_F(ServerTest, ConceptsRelationsAndACycleRefused) {
  HttpResult nature = client().Post("/v1/concepts", {{"name", "nature"}}, token("expert"));
  ASSERT_EQ(nature.status, 201) << nature.body;
  const int64_t nature_id = nature.json()["id"];
  EXPECT_EQ(nature.json()["phrase"], "nature");
  EXPECT_EQ(nature.json()["kind"], "environment");
  HttpResult forest = client().Post(
      "/v1/concepts", {{"name", "forest"}, {"aliases", {"woodland"}}, {"kind", "reference"}},
      token("expert"));
  ASSERT_EQ(forest.status, 201) << forest.body;
  const int64_t forest_id = forest.json()["id"];
  EXPECT_EQ(forest.json()["aliases"], json({"woodland"}));
  EXPECT_EQ(client().Post("/v1/concepts", {{"name", "Nature"}}, token("expert")).status, 409);

  HttpResult is_a = client().Post(Path("/v1/concepts", forest_id, "/relations"),
                                  {{"type", "is_a"}, {"to", "nature"}}, token("expert"));
  ASSERT_EQ(is_a.status, 201) << is_a.body;
  const int64_t relation_id = is_a.json()["id"];
  EXPECT_EQ(is_a.json()["from"], forest_id);
  EXPECT_EQ(is_a.json()["to"], nature_id);
  EXPECT_EQ(is_a.json()["type"], "is_a");
  EXPECT_EQ(is_a.json()["author"], "alice");

  HttpResult cycle = client().Post(Path("/v1/concepts", nature_id, "/relations"),
                                   {{"type", "is_a"}, {"to", forest_id}}, token("expert"));
  ASSERT_EQ(cycle.status, 422) << cycle.body;
  EXPECT_EQ(cycle.json()["type"], "/problems/cycle");
  EXPECT_NE(cycle.json()["detail"].get<std::string>().find("nature is_a forest is_a nature"),
            std::string::npos)
      << cycle.body;

  json all = client().Get("/v1/concepts", token("auditor")).json();
  EXPECT_EQ(all["concepts"].size(), 2u);
  ASSERT_EQ(all["relations"].size(), 1u);
  EXPECT_EQ(all["relations"][0]["id"], relation_id);

  HttpResult graph =
      client().Get(Path("/v1/concepts", nature_id, "/graph?depth=1"), token("expert"));
  ASSERT_EQ(graph.status, 200) << graph.body;
  EXPECT_EQ(graph.json()["nodes"], json({{{"id", nature_id}, {"name", "nature"}},
                                         {{"id", forest_id}, {"name", "forest"}}}));
  EXPECT_EQ(graph.json()["edges"],
            json({{{"from", forest_id}, {"to", nature_id}, {"type", "is_a"}}}));
  json alone =
      client().Get(Path("/v1/concepts", nature_id, "/graph?depth=0"), token("expert")).json();
  EXPECT_EQ(alone["nodes"].size(), 1u);
  EXPECT_EQ(alone["edges"].size(), 0u);

  // A related concept cannot go before its relations.
  EXPECT_EQ(client().Delete(Path("/v1/concepts", nature_id), token("expert")).status, 409);
  HttpResult unrelate = client().Delete(Path("/v1/relations", relation_id), token("expert"));
  ASSERT_EQ(unrelate.status, 200) << unrelate.body;
  EXPECT_EQ(unrelate.json()["id"], relation_id);
  EXPECT_EQ(client().Delete(Path("/v1/relations", relation_id), token("expert")).status, 404);
  HttpResult gone = client().Delete(Path("/v1/concepts", nature_id), token("expert"));
  ASSERT_EQ(gone.status, 200) << gone.body;
  EXPECT_EQ(gone.json()["name"], "nature");
  EXPECT_EQ(client().Get(Path("/v1/concepts", nature_id, "/graph"), token("expert")).status, 404);

  std::vector<json> events = EventsOf(*api_, "knowledge.changed");
  ASSERT_EQ(events.size(), 5u);
  EXPECT_EQ(events[2], json({{"action", "created"}, {"entity", "relation"}, {"id", relation_id}}));
  EXPECT_EQ(events[4], json({{"action", "deleted"}, {"entity", "concept"}, {"id", nature_id}}));
}

TEST_F(ServerTest, IsAGraphPathShowsInThePreview) {
  const int64_t wilderness =
      client().Post("/v1/concepts", {{"name", "wilderness"}}, token("expert")).json()["id"];
  const int64_t forest =
      client().Post("/v1/concepts", {{"name", "forest"}}, token("expert")).json()["id"];
  ASSERT_EQ(client()
                .Post(Path("/v1/concepts", forest, "/relations"),
                      {{"type", "is_a"}, {"to", wilderness}}, token("expert"))
                .status,
            201);
  json envs = client()
                  .Post("/v1/statements/preview", {{"text", "not competent in wilderness"}},
                        token("expert"))
                  .json()["environments"];
  // "wilderness" has no word vector; only the graph relates it, to the forest.
  ASSERT_EQ(envs.size(), 3u) << envs.dump();
  EXPECT_EQ(envs[0]["environment"], "forest");
  EXPECT_EQ(envs[0]["p"], 1.0);
  EXPECT_NE(envs[0]["path"].get<std::string>().find("forest is_a wilderness"), std::string::npos);
  EXPECT_EQ(envs[1]["p"], 0.0);
}

TEST_F(ServerTest, EnvironmentsAreTheReferenceSet) {
  HttpResult r = client().Get("/v1/environments", token("auditor"));
  ASSERT_EQ(r.status, 200) << r.body;
  std::map<std::string, int> images;
  const json body = r.json();
  for (const json& e : body["environments"]) images[e["name"]] = e["images"];
  EXPECT_EQ(images, (std::map<std::string, int>{{"forest", 4}, {"kitchen", 4}, {"office", 4}}));
}

TEST_F(ServerTest, CreatingASkillIsIdempotent) {
  HttpResult first =
      client().Post("/v1/skills", {{"name", "person detection"}, {"description", "find people"}},
                    token("expert"));
  ASSERT_EQ(first.status, 201) << first.body;
  EXPECT_EQ(first.json()["name"], "person detection");
  EXPECT_EQ(first.json()["description"], "find people");
  HttpResult again = client().Post("/v1/skills", {{"name", "Person Detection"}}, token("expert"));
  ASSERT_EQ(again.status, 200) << again.body;
  EXPECT_EQ(again.json(), first.json());
  json skills = client().Get("/v1/skills", token("auditor")).json()["skills"];
  ASSERT_EQ(skills.size(), 2u);  // the default skill and this one
  EXPECT_EQ(client().Post("/v1/skills", {{"name", "  "}}, token("expert")).json()["field"], "name");
}

TEST_F(ServerTest, AuditorReadsKnowledgeButCannotChangeIt) {
  EXPECT_EQ(client().Get("/v1/statements", token("auditor")).status, 200);
  EXPECT_EQ(client().Get("/v1/concepts", token("auditor")).status, 200);
  HttpResult post =
      client().Post("/v1/statements", {{"text", "not competent in nature"}}, token("auditor"));
  EXPECT_EQ(post.status, 403);
  EXPECT_EQ(post.json()["type"], "/problems/forbidden");
  EXPECT_EQ(client().Post("/v1/concepts", {{"name", "nature"}}, token("auditor")).status, 403);
  EXPECT_EQ(client().Post("/v1/skills", {{"name", "x"}}, token("auditor")).status, 403);
  EXPECT_EQ(client().Get("/v1/statements", token("robot")).status, 403);
  EXPECT_EQ(client().Get("/v1/statements", "").status, 401);
  // The admin passes every check.
  EXPECT_EQ(client().Post("/v1/concepts", {{"name", "nature"}}, token("admin")).status, 201);
}

TEST_F(ServerTest, BadKnowledgeInputNamesTheField) {
  auto field_of = [&](const std::string& path, const json& body) {
    HttpResult r = client().Post(path, body, token("expert"));
    EXPECT_EQ(r.status, 400) << path << " " << body.dump() << " " << r.body;
    return r.json()["field"];
  };
  EXPECT_EQ(field_of("/v1/statements", json::object()), "text");
  EXPECT_EQ(field_of("/v1/statements", {{"text", 5}}), "text");
  EXPECT_EQ(field_of("/v1/statements", {{"polarity", "maybe"}, {"concept", "nature"}}), "polarity");
  EXPECT_EQ(field_of("/v1/statements", {{"polarity", "competent"}}), "concept");
  EXPECT_EQ(field_of("/v1/statements", {{"text", "competent in nature"}, {"weight", 2}}), "weight");
  EXPECT_EQ(
      field_of("/v1/statements", {{"text", "competent in nature"}, {"polarity", "competent"}}),
      "text");
  EXPECT_EQ(field_of("/v1/statements", {{"text", std::string(1001, 'a')}}), "text");
  EXPECT_EQ(field_of("/v1/statements/parse", {{"sentence", "x"}}), "text");
  EXPECT_EQ(field_of("/v1/concepts", {{"name", "x"}, {"aliases", "y"}}), "aliases");
  EXPECT_EQ(field_of("/v1/concepts", {{"name", "x"}, {"kind", "planet"}}), "kind");
  const int64_t id =
      client().Post("/v1/concepts", {{"name", "nature"}}, token("expert")).json()["id"];
  const std::string relations = Path("/v1/concepts", id, "/relations");
  EXPECT_EQ(field_of(relations, {{"type", "part_of"}, {"to", 1}}), "type");
  EXPECT_EQ(field_of(relations, {{"type", "is_a"}, {"to", true}}), "to");
  EXPECT_EQ(field_of(relations, {{"type", "is_a"}, {"to", id}}), "to");  // a self-loop
  EXPECT_EQ(client().Post(relations, {{"type", "is_a"}, {"to", "nowhere"}}, token("expert")).status,
            404);
  EXPECT_EQ(client()
                .Post("/v1/concepts/77/relations", {{"type", "is_a"}, {"to", id}}, token("expert"))
                .status,
            404);
  EXPECT_EQ(client().Get("/v1/statements/999", token("expert")).status, 404);
  EXPECT_EQ(client().Get("/v1/statements/abc", token("expert")).status, 404);
  EXPECT_EQ(
      client().Get(Path("/v1/concepts", id, "/graph?depth=9"), token("expert")).json()["field"],
      "depth");
  HttpResult if_match =
      client().Request("DELETE", "/v1/statements/1", "",
                       {"Authorization: Bearer " + token("expert"), "If-Match: *"});
  EXPECT_EQ(if_match.status, 400);
  EXPECT_EQ(if_match.json()["field"], "If-Match");
}

}  // namespace
}  // namespace kenning::testing
