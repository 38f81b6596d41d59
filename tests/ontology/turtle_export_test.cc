#include "ontology/turtle_export.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "tests/ontology/temp_dir.h"

namespace kenning::ontology {
namespace {

// Runs a shell command, returning its combined output and exit status.
int RunShell(const std::string& command, std::string* output) {
  std::FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) output->append(buffer, n);
  return pclose(pipe);
}

bool HaveRapper() {
  std::string ignored;
  return RunShell("command -v rapper", &ignored) == 0;
}

Knowledge SampleKnowledge() {
  Knowledge k;
  k.skills = {{1, "default", "the main task", "kenning", "2024-01-01T00:00:00.000Z"}};
  k.concepts = {
      {1,
       "nature",
       "nature",
       {"natural"},
       ConceptKind::kEnvironment,
       "alice",
       "2024-01-01T00:00:01.000Z"},
      {2,
       "forest \"quoted\"\nline",
       "forest",
       {},
       ConceptKind::kEnvironment,
       "bob",
       "2024-01-01T00:00:02.000Z"},
      {3,
       "caf\xC3\xA9",
       "cafe",
       {"a\\b", "tab\there"},
       ConceptKind::kReference,
       "carol",
       "2024-01-01T00:00:03.000Z"},
  };
  k.relations = {
      {1, 2, 1, RelationType::kIsA, 0.75, "alice", "2024-01-01T00:00:04.000Z"},
      {2, 3, 1, RelationType::kRelatedTo, std::nullopt, "bob", "2024-01-01T00:00:05.000Z"},
  };
  CompetenceStatement s1;
  s1.id = 1;
  s1.polarity = Polarity::kNotCompetent;
  s1.concept_text = "nature environments";
  s1.skill = "default";
  s1.weight = 0.5;
  s1.note = "seen \x01 at night";  // a control character must be escaped
  s1.author = s1.updated_by = "alice";
  s1.created_at = s1.updated_at = "2024-01-02T00:00:00.000Z";
  CompetenceStatement s2 = s1;
  s2.id = 2;
  s2.polarity = Polarity::kCompetent;
  s2.weight.reset();
  s2.note.clear();
  s2.source_text = "competent in corridors";
  s2.version = 3;
  s2.deleted = true;
  k.statements = {s1, s2};
  return k;
}

TEST(TurtleExportTest, EscapesLiterals) {
  EXPECT_EQ(TurtleLiteral("plain"), "\"plain\"");
  EXPECT_EQ(TurtleLiteral("a\"b\\c\nd\re\tf"), "\"a\\\"b\\\\c\\nd\\re\\tf\"");
  EXPECT_EQ(TurtleLiteral(std::string("x\x01y", 3)), "\"x\\u0001y\"");
  EXPECT_EQ(TurtleLiteral("caf\xC3\xA9"), "\"caf\xC3\xA9\"");
  EXPECT_EQ(TurtleLiteral("bad\xC3"), "\"bad\\uFFFD\"");
}

TEST(TurtleExportTest, RapperParsesTheExpectedTriples) {
  if (!HaveRapper()) GTEST_SKIP() << "rapper not installed (apt-get install -y raptor2-utils)";
  TempDir dir;
  std::filesystem::path file = dir.path() / "knowledge.ttl";
  std::ofstream(file) << KnowledgeToTurtle(SampleKnowledge());
  // Triples by hand: skill 5; concepts 8 + 7 + 9 (2 types, label, phrase,
  // kind, creator, created, one per alias); relations (1 edge + 6, + weight)
  // 8 + 7; statements 10 (+weight +note) = 12 and 10 (+sourceText) = 11.
  std::string output;
  ASSERT_EQ(RunShell("rapper -i turtle -c " + file.string(), &output), 0) << output;
  EXPECT_NE(output.find("returned 67 triples"), std::string::npos) << output;

  std::string ntriples;
  ASSERT_EQ(RunShell("rapper -q -i turtle -o ntriples " + file.string(), &ntriples), 0);
  EXPECT_NE(ntriples.find("<https://w3id.org/kenning/concept/c2> "
                          "<http://www.w3.org/2000/01/rdf-schema#subClassOf> "
                          "<https://w3id.org/kenning/concept/c1>"),
            std::string::npos);
  EXPECT_NE(ntriples.find("\"forest \\\"quoted\\\"\\nline\""), std::string::npos) << ntriples;
}

}  // namespace
}  // namespace kenning::ontology
