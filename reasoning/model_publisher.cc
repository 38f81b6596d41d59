#include "reasoning/model_publisher.h"

#include <utility>
#include <vector>

#include "reasoning/competence_service_internal.h"

namespace kenning::reasoning {

ModelPublisher::ModelPublisher(ontology::Store& store, std::string embedder)
    : store_(store),
      embedder_(std::move(embedder)),
      indexer_([this](const std::string& skill, const std::atomic<bool>& cancel) {
        return IndexSkill(skill, cancel);
      }) {}

void ModelPublisher::PublishMemory(std::shared_ptr<const ModelSnapshot> next,
                                   const std::string& skill) {
  Publish(next);
  ScheduleIndexing(*next, skill);
}

void ModelPublisher::ScheduleAll() {
  std::shared_ptr<const ModelSnapshot> snap = current();
  for (const auto& [name, model] : snap->skills) ScheduleIndexing(*snap, name);
}

std::vector<Experience> ModelPublisher::InSpace(
    const VisualSpace& visual, const std::vector<ontology::MemoryExperience>& stored) const {
  std::vector<Experience> items;
  for (const auto& h : stored) {
    // Vectors of another embedder are not comparable with this space.
    if (h.embedder != embedder_ || static_cast<int>(h.embedding.size()) != visual.dim()) {
      continue;
    }
    items.push_back({h.id, h.competent, h.source, service_internal::ToVector(h.embedding)});
  }
  return items;
}

StatusOr<Memory> ModelPublisher::MemoryFromStore(const VisualSpace& visual,
                                                 const std::string& skill) const {
  KENNING_ASSIGN_OR_RETURN(auto stored, store_.ListExperiences(skill));
  return Memory::Build(visual, InSpace(visual, stored));
}

StatusOr<std::vector<Experience>> ModelPublisher::PromptExperiences(const VisualSpace& visual,
                                                                    int64_t prompt_id) const {
  KENNING_ASSIGN_OR_RETURN(auto stored, store_.ListPromptExperiences(prompt_id));
  return InSpace(visual, stored);
}

void ModelPublisher::ScheduleIndexing(const ModelSnapshot& snap, const std::string& skill) {
  auto it = snap.skills.find(skill);
  if (it == snap.skills.end() || !it->second.memory->NeedsIndex(*snap.visual)) return;
  indexer_.Schedule(skill);
}

std::optional<bool> ModelPublisher::IndexSkill(const std::string& skill,
                                               const std::atomic<bool>& cancel) {
  // Build over the memory published now; answers meanwhile append to newer
  // memories, which adopt the graphs and search the rows after them exactly.
  std::shared_ptr<const ModelSnapshot> snap = current();
  std::shared_ptr<const Memory> memory = snap->Skill(skill).memory;
  if (!memory->NeedsIndex(*snap->visual)) return std::nullopt;
  StatusOr<Memory> indexed = memory->Indexed(*snap->visual, &cancel);
  if (!indexed.ok()) return false;
  std::unique_lock<std::mutex> write_lock = LockWriters();
  std::shared_ptr<const ModelSnapshot> now = current();
  Memory adopted = now->Skill(skill).memory->WithGraphsOf(*indexed);
  if (adopted.indexed_rows() != indexed->size()) return false;
  auto next = std::make_shared<ModelSnapshot>(*now);
  next->skills[skill].memory = std::make_shared<const Memory>(std::move(adopted));
  PublishMemory(std::move(next), skill);  // rows answered during the build
  return true;
}

}  // namespace kenning::reasoning
