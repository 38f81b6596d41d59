#include "ontology/statement_parser.h"

#include <gtest/gtest.h>

namespace kenning::ontology {
namespace {

struct Case {
  const char* text;
  Polarity polarity;
  const char* concept_text;
  const char* skill;
};

TEST(StatementParserTest, AcceptsEveryDocumentedForm) {
  const Polarity kNot = Polarity::kNotCompetent;
  const Polarity kYes = Polarity::kCompetent;
  const Case cases[] = {
      {"not competent in nature", kNot, "nature", ""},
      {"is not competent in nature environments", kNot, "nature environments", ""},
      {"incompetent in lab rooms", kNot, "lab rooms", ""},
      {"competent in corridors", kYes, "corridors", ""},
      {"can detect people in corridors", kYes, "corridors", "person detection"},
      {"cannot detect people in forests", kNot, "forests", "person detection"},
      {"can't detect people in forests", kNot, "forests", "person detection"},
      {"can not detect people in forests", kNot, "forests", "person detection"},
      {"not competent at person detection in forests", kNot, "forests", "person detection"},
      {"competent at detecting cars in streets", kYes, "streets", "car detection"},
      {"competent for navigation in offices", kYes, "offices", "navigation"},
      {"The robot is not competent in nature.", kNot, "nature", ""},
      {"I am competent in the kitchen!", kYes, "kitchen", ""},
      {"It is incompetent in forests", kNot, "forests", ""},
      {"it's competent in corridors", kYes, "corridors", ""},
      {"i'm not competent in a lab room", kNot, "lab room", ""},
      {"The robot isn't competent in rain", kNot, "rain", ""},
      {"  NOT   Competent IN   Nature  ", kNot, "nature", ""},
      {"the robot is able to track people in stores", kYes, "stores", "person tracking"},
      {"the robot is unable to detect people in forests", kNot, "forests", "person detection"},
      {"it is not able to detect people in forests", kNot, "forests", "person detection"},
      {"robot can recognise faces in offices", kYes, "offices", "face recognition"},
      {"can open doors in kitchens", kYes, "kitchens", "open doors"},
      {"not incompetent in corridors", kYes, "corridors", ""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    auto parsed = ParseStatement(c.text);
    ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
    EXPECT_EQ(parsed->polarity, c.polarity);
    EXPECT_EQ(parsed->concept_text, c.concept_text);
    EXPECT_EQ(parsed->skill, c.skill);
  }
}

TEST(StatementParserTest, RejectsOtherTextListingTheForms) {
  const char* rejected[] = {
      "",
      "   ",
      "nature",
      "competent",
      "not competent",
      "competent in",
      "competent nature",
      "the robot likes forests",
      "can detect people",
      "can in forests",
      "not competent at in forests",
      "competent at person detection",
  };
  for (const char* text : rejected) {
    SCOPED_TRACE(text);
    auto parsed = ParseStatement(text);
    ASSERT_FALSE(parsed.ok());
    EXPECT_EQ(parsed.status().code(), StatusCode::kInvalidArgument);
    const std::string& message = parsed.status().message();
    EXPECT_NE(message.find("competent [at SKILL] in CONCEPT"), std::string::npos) << message;
    EXPECT_NE(message.find("can|cannot|can't VERB-PHRASE in CONCEPT"), std::string::npos);
    EXPECT_NE(message.find("incompetent"), std::string::npos);
  }
}

TEST(StatementParserTest, AcceptedFormsNameEachForm) {
  std::string_view forms = AcceptedStatementForms();
  EXPECT_NE(forms.find("not competent in nature"), std::string_view::npos);
  EXPECT_NE(forms.find("is able to"), std::string_view::npos);
}

}  // namespace
}  // namespace kenning::ontology
