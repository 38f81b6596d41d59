// `kenning knowledge export|import|seed|state`: the experts' knowledge in the
// store of --data DIR (or --store URI).

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "base/paths.h"
#include "cli/command_registry.h"
#include "cli/command_table.h"
#include "ontology/default_graph.h"
#include "ontology/knowledge_json.h"
#include "ontology/statement_parser.h"
#include "ontology/store_location.h"
#include "ontology/turtle_export.h"

namespace kenning::cli {
namespace {

struct KnowledgeOptions {
  std::string data;
  std::string store;
  std::string file;
  bool turtle = false;
  bool replace = false;
  std::string places365;
  bool shared_places365 = false;
  std::string text;
  std::string skill;
};

void RunExport(const KnowledgeOptions& o) {
  auto store = ontology::OpenStoreAt({o.data, o.store}, ontology::StoreAccess::kExisting);
  if (!store.ok()) Fail(store.status());
  auto knowledge = (*store)->ExportKnowledge();
  if (!knowledge.ok()) Fail(knowledge.status());
  std::string text =
      o.turtle ? ontology::KnowledgeToTurtle(*knowledge) : ontology::KnowledgeToJson(*knowledge);
  if (o.file == "-") {
    std::fwrite(text.data(), 1, text.size(), stdout);
    return;
  }
  std::ofstream out(o.file, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) Fail(FailedPreconditionError("cannot write '" + o.file + "'"));
  std::fprintf(stderr, "kenning: wrote %zu concepts, %zu relations, %zu statements to %s\n",
               knowledge->concepts.size(), knowledge->relations.size(),
               knowledge->statements.size(), o.file.c_str());
}

void RunImport(const KnowledgeOptions& o) {
  if (o.turtle) {
    Fail(InvalidArgumentError("import reads the JSON knowledge file only; Turtle is export-only"));
  }
  auto knowledge = ontology::ReadKnowledgeFile(o.file);
  if (!knowledge.ok()) Fail(knowledge.status());
  auto store = ontology::OpenStoreAt({o.data, o.store});
  if (!store.ok()) Fail(store.status());
  Status status = (*store)->ImportKnowledge(
      *knowledge, o.replace ? ontology::ImportMode::kReplace : ontology::ImportMode::kIntoEmpty,
      ontology::LocalOperator());
  if (!status.ok()) Fail(status);
  std::printf("imported %zu skills, %zu concepts, %zu relations, %zu statements\n",
              knowledge->skills.size(), knowledge->concepts.size(), knowledge->relations.size(),
              knowledge->statements.size());
}

void RunSeed(const KnowledgeOptions& o) {
  ontology::DefaultGraphSources sources;
  if (!o.places365.empty()) sources.places365 = o.places365;
  if (o.shared_places365) {
    sources.places365 = FindSharedData("places365");
    if (!sources.places365) {
      Fail(NotFoundError("no places365 folder under " + SharedDataPath().string() +
                         "; set KENNING_SHARED or pass --places365 DIR"));
    }
  }
  auto store = ontology::OpenStoreAt({o.data, o.store});
  if (!store.ok()) Fail(store.status());
  // The reference environments the store serves are placed under the broad
  // concepts; without a reference set, the broad concepts alone.
  if (auto refs = (*store)->LoadReferenceSet(); refs.ok()) {
    for (const auto& e : refs->environments) sources.environments.push_back(e.name);
  }
  auto result = ontology::SeedDefaultGraph(**store, sources, ontology::SeedActor());
  if (!result.ok()) Fail(result.status());
  std::printf(
      "added %lld concepts, %lld aliases and %lld relations (%lld left out)\n",
      static_cast<long long>(result->concepts_added), static_cast<long long>(result->aliases_added),
      static_cast<long long>(result->relations_added), static_cast<long long>(result->left_out));
}

void RunState(const KnowledgeOptions& o) {
  auto parsed = ontology::ParseStatement(o.text);
  if (!parsed.ok()) Fail(parsed.status());
  ontology::StatementDraft draft;
  draft.polarity = parsed->polarity;
  draft.concept_text = parsed->concept_text;
  draft.skill = o.skill.empty() ? parsed->skill : o.skill;
  draft.source_text = o.text;
  auto store = ontology::OpenStoreAt({o.data, o.store});
  if (!store.ok()) Fail(store.status());
  auto statement = (*store)->CreateStatement(draft, ontology::LocalOperator());
  if (!statement.ok()) Fail(statement.status());
  std::printf("statement %lld: %s in '%s' (skill '%s'), version %lld\n",
              static_cast<long long>(statement->id),
              std::string(ontology::PolarityName(statement->polarity)).c_str(),
              statement->concept_text.c_str(), statement->skill.c_str(),
              static_cast<long long>(statement->version));
}

static CommandRegistration reg(Command("knowledge").order, [](CLI::App& root) {
  auto o = std::make_shared<KnowledgeOptions>();
  auto* knowledge = AddCommand(root, "knowledge");
  knowledge->require_subcommand(1);
  auto add_data = [&](CLI::App* sub) {
    AddStoreOption(sub, &o->store,
                   sub->add_option("--data", o->data, "Data folder holding kenning.db"));
  };

  auto* exp = knowledge->add_subcommand("export", "Write the knowledge as JSON (or Turtle)");
  add_data(exp);
  exp->add_option("file", o->file, "Output file, '-' for stdout")->required();
  exp->add_flag("--turtle", o->turtle, "Write RDF Turtle for ontology tools instead of JSON");
  exp->callback([o] { RunExport(*o); });

  auto* imp = knowledge->add_subcommand("import", "Load a JSON knowledge file (exact ids)");
  add_data(imp);
  imp->add_option("file", o->file, "A file written by 'kenning knowledge export'")->required();
  imp->add_flag("--replace", o->replace, "Replace the knowledge already in the store");
  imp->add_flag("--turtle", o->turtle, "(not supported: import reads JSON)");
  imp->callback([o] { RunImport(*o); });

  auto* seed = knowledge->add_subcommand(
      "seed",
      "Add the default graph (broad concepts such as nature, indoor, water; the reference "
      "environments under them; Places365 labels), authored by 'kenning'");
  add_data(seed);
  seed->add_option("--places365", o->places365, "Folder with the Places365 label files");
  seed->add_flag("--shared-places365", o->shared_places365,
                 "Use places365/ under the shared data folder (KENNING_SHARED)");
  seed->callback([o] { RunSeed(*o); });

  auto* state = knowledge->add_subcommand("state", "Add a competence statement written in English");
  add_data(state);
  state->add_option("text", o->text, "e.g. \"not competent in nature\"")->required();
  state->add_option("--skill", o->skill, "Skill, when the sentence names none");
  state->footer(std::string("Accepted forms:\n") + std::string(ontology::AcceptedStatementForms()));
  state->callback([o] { RunState(*o); });
});

}  // namespace
}  // namespace kenning::cli
