#ifndef KENNING_REASONING_MODEL_PUBLISHER_H_
#define KENNING_REASONING_MODEL_PUBLISHER_H_

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "base/status_or.h"
#include "ontology/store.h"
#include "reasoning/memory_indexer.h"
#include "reasoning/model_snapshot.h"

namespace kenning::reasoning {

//! The snapshot assessments read and its rebuilds: the writers publish a
//! new immutable ModelSnapshot after each committed change, and a skill's
//! memory that grew past MemoryIndexConfig::approximate_above is indexed on
//! one background thread and published again with its graphs.
//!
//! Thread-safety: `current()` may be called from any thread and waits for
//! nothing. Writers (answers, retractions, knowledge reloads, the indexer's
//! adoption of graphs) hold `LockWriters()` from reading `current()` to
//! their `Publish`, so no change is built on a snapshot another writer has
//! already replaced.
class ModelPublisher {
 public:
  //! `store` must outlive the publisher; `embedder` names the vectors that
  //! belong to this visual space (others are skipped by MemoryFromStore).
  ModelPublisher(ontology::Store& store, std::string embedder);
  ModelPublisher(const ModelPublisher&) = delete;
  ModelPublisher& operator=(const ModelPublisher&) = delete;

  std::shared_ptr<const ModelSnapshot> current() const { return snapshot_.load(); }

  //! The writers' lock (see the class comment).
  std::unique_lock<std::mutex> LockWriters() { return std::unique_lock<std::mutex>(write_mu_); }

  //! Makes `next` the snapshot assessments read; the caller holds
  //! LockWriters, except at start before any other thread runs.
  void Publish(std::shared_ptr<const ModelSnapshot> next) { snapshot_.store(std::move(next)); }
  //! Publishes `next`, whose memory of `skill` changed, and queues the skill
  //! for indexing when that memory needs graphs; the caller holds LockWriters.
  void PublishMemory(std::shared_ptr<const ModelSnapshot> next, const std::string& skill);
  //! Queues every skill of the current snapshot that needs graphs.
  void ScheduleAll();

  //! The skill's active experiences in the store, as a memory in `visual`.
  StatusOr<Memory> MemoryFromStore(const VisualSpace& visual, const std::string& skill) const;
  //! The active experiences an answer to the prompt added, in `visual`.
  StatusOr<std::vector<Experience>> PromptExperiences(const VisualSpace& visual,
                                                      int64_t prompt_id) const;

  //! Blocks until no memory waits for its graphs.
  void WaitForIndexing() { indexer_.Wait(); }
  MemoryIndexer::Counts index_counts() const { return indexer_.counts(); }

 private:
  // The stored experiences of this space's embedder and dimension.
  std::vector<Experience> InSpace(const VisualSpace& visual,
                                  const std::vector<ontology::MemoryExperience>& stored) const;
  void ScheduleIndexing(const ModelSnapshot& snap, const std::string& skill);
  // Builds and publishes graphs for the skill's memory (on the indexer's
  // thread): nullopt when it needed none, else whether they were published.
  std::optional<bool> IndexSkill(const std::string& skill, const std::atomic<bool>& cancel);

  ontology::Store& store_;
  const std::string embedder_;
  std::atomic<std::shared_ptr<const ModelSnapshot>> snapshot_;
  std::mutex write_mu_;
  // Last: destroyed first, so a build under way stops before the rest goes.
  MemoryIndexer indexer_;
};

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_MODEL_PUBLISHER_H_
