#ifndef KENNING_ONTOLOGY_MEMORY_RECORDS_H_
#define KENNING_ONTOLOGY_MEMORY_RECORDS_H_

// Records of CA-zero's memory as the store keeps them: experiences (the
// memory H), observations waiting for the next answer, and feedback prompts.
// Embeddings are plain float vectors with the name of the embedder that made
// them; the store checks nothing about their meaning beyond dimension > 0.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/status_or.h"

namespace kenning::ontology {

//! Where an experience came from: a human answer, propagation to the frames
//! between two answers, or an import.
enum class ExperienceSource { kHuman, kPropagated, kImported };

std::string_view ExperienceSourceName(ExperienceSource source);  //!< "human", ...
StatusOr<ExperienceSource> ParseExperienceSource(std::string_view name);

struct ExperienceDraft {
  std::string skill;  //!< empty means kDefaultSkill
  std::vector<float> embedding;
  std::string embedder;  //!< name and version of the embedder that made it
  bool competent = false;
  ExperienceSource source = ExperienceSource::kHuman;
  std::optional<int64_t> prompt_id;  //!< the answered prompt, for human ones
  std::string batch;                 //!< propagation batch id; RetractBatch undoes a batch
  std::string robot;
  std::string session;
};

//! One element h of the memory H, labelled competent or not.
struct MemoryExperience {
  int64_t id = 0;
  std::string skill;
  std::vector<float> embedding;
  std::string embedder;
  bool competent = false;
  ExperienceSource source = ExperienceSource::kHuman;
  std::optional<int64_t> prompt_id;
  std::string batch;
  std::string robot;
  std::string session;
  std::string created_by;
  std::string created_at;  //!< UTC ISO-8601 with ms

  friend bool operator==(const MemoryExperience&, const MemoryExperience&) = default;
};

//! A frame seen while a prompt near it was open: it joined that prompt and
//! waits for its answer to be labelled (see Store::AnswerPrompt).
struct ObservationDraft {
  std::string robot;
  std::string session;
  std::string skill;
  std::vector<float> embedding;
  std::string embedder;
  std::string assessment_id;  //!< the audited assessment it came from
  int64_t prompt_id = 0;      //!< the pending prompt it joined
};

struct Observation {
  int64_t id = 0;
  std::string robot;
  std::string session;
  std::string skill;
  std::vector<float> embedding;
  std::string embedder;
  std::string assessment_id;
  std::string observed_at;
  //! The prompt it joined; nullopt for rows stored before observations
  //! named their prompt (schema version 2).
  std::optional<int64_t> prompt_id;

  friend bool operator==(const Observation&, const Observation&) = default;
};

enum class PromptStatus { kPending, kAnswered };

std::string_view PromptStatusName(PromptStatus status);  //!< "pending" / "answered"
StatusOr<PromptStatus> ParsePromptStatus(std::string_view name);

struct PromptDraft {
  std::string robot;
  std::string skill;
  std::string session;
  std::string thumbnail_jpeg;  //!< JPEG bytes (may be empty)
  std::vector<float> embedding;
  std::string embedder;
  double p_known = 0.0;
  std::string context_json = "{}";  //!< what the robot reported; a JSON object
};

//! A question to a human: "is the robot competent here?"
struct FeedbackPrompt {
  int64_t id = 0;
  PromptStatus status = PromptStatus::kPending;
  std::string robot;
  std::string skill;
  std::string session;
  std::string thumbnail_jpeg;
  std::vector<float> embedding;
  std::string embedder;
  double p_known = 0.0;
  std::string context_json;
  std::optional<bool> answer;  //!< competent?, once answered
  std::string comment;
  std::string answered_by;
  std::string answered_at;
  std::optional<int64_t> experience_id;  //!< the memory entry the answer made
  std::string created_at;

  friend bool operator==(const FeedbackPrompt&, const FeedbackPrompt&) = default;
};

struct PromptFilter {
  std::optional<PromptStatus> status;
  std::string robot;  //!< empty: any
  std::string skill;  //!< empty: any
  int64_t limit = 100;
  bool with_blobs = false;  //!< include thumbnails and embeddings
};

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_MEMORY_RECORDS_H_
