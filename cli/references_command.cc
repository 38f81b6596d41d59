// `kenning references`: build a reference set from an image folder, import
// one from embeddings computed elsewhere, and describe a reference file.

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "base/paths.h"
#include "cli/command_registry.h"
#include "cli/command_table.h"
#include "references/reference_accuracy.h"
#include "references/reference_builder.h"
#include "references/reference_import.h"
#include "references/reference_places365.h"
#include "references/reference_set.h"
#include "vision/embedder_factory.h"

namespace kenning::cli {
namespace {

struct ReferencesOptions {
  std::string dir, output, embedder = "mobilenetv2", model, dataset, places365, file;
  std::string embeddings, labels, embedder_name, embedder_version, heldout;
  int threads = 0, limit = 0;
  bool no_places365 = false, no_progress = false, json = false;
};

// Places365 labels from --places365, else from the shared data when present.
std::optional<references::Places365Labels> LoadPlaces(const ReferencesOptions& o) {
  if (o.no_places365) return std::nullopt;
  std::optional<std::filesystem::path> folder =
      o.places365.empty() ? FindSharedData("places365") : std::filesystem::path(o.places365);
  if (!folder) return std::nullopt;
  StatusOr<references::Places365Labels> labels = references::Places365Labels::LoadFolder(*folder);
  if (!labels.ok()) Fail(labels.status());
  return std::move(labels).value();
}

void Save(const references::ReferenceSet& set, const std::string& output) {
  Status saved = references::SaveReferenceSet(set, output);
  if (!saved.ok()) Fail(saved);
}

void RunBuild(const ReferencesOptions& o) {
  StatusOr<std::unique_ptr<vision::VisualEmbedder>> embedder =
      vision::MakeEmbedder(o.embedder, o.model);
  if (!embedder.ok()) Fail(embedder.status());
  std::optional<references::Places365Labels> places = LoadPlaces(o);
  references::ReferenceBuildOptions options;
  options.threads = o.threads;
  options.max_per_environment = o.limit;
  options.dataset = o.dataset;
  options.progress = !o.no_progress;
  options.places = places ? &*places : nullptr;
  auto start = std::chrono::steady_clock::now();
  StatusOr<references::ReferenceSet> set =
      references::BuildReferenceSet(o.dir, **embedder, options);
  if (!set.ok()) Fail(set.status());
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Save(*set, o.output);
  std::printf("wrote %s: %lld images in %zu environments, %d-d, %s, in %.1f s (%.1f images/s)\n",
              o.output.c_str(), static_cast<long long>(set->image_count()),
              set->environments.size(), set->dim, set->embedder_version.c_str(), seconds,
              static_cast<double>(set->image_count()) / seconds);
}

void RunImport(const ReferencesOptions& o) {
  std::optional<references::Places365Labels> places = LoadPlaces(o);
  references::ReferenceImportOptions options;
  options.embedder_name = o.embedder_name;
  options.embedder_version = o.embedder_version;
  options.dataset = o.dataset;
  options.places = places ? &*places : nullptr;
  StatusOr<references::ReferenceSet> set =
      references::ImportReferenceSet(o.embeddings, o.labels, options);
  if (!set.ok()) Fail(set.status());
  Save(*set, o.output);
  std::printf("wrote %s: %lld vectors in %zu environments, %d-d\n", o.output.c_str(),
              static_cast<long long>(set->image_count()), set->environments.size(), set->dim);
}

void RunInfo(const ReferencesOptions& o) {
  StatusOr<references::ReferenceSet> set = references::LoadReferenceSet(o.file);
  if (!set.ok()) Fail(set.status());
  if (o.json) {
    nlohmann::json envs = nlohmann::json::array();
    for (const auto& e : set->environments) {
      envs.push_back({{"name", e.name},
                      {"phrase", e.phrase},
                      {"aliases", e.aliases},
                      {"kind", references::SceneKindName(e.kind)},
                      {"images", e.embeddings.rows()}});
    }
    nlohmann::json j = {
        {"file", o.file},
        {"embedder", {{"name", set->embedder_name}, {"version", set->embedder_version}}},
        {"dataset", set->dataset},
        {"dim", set->dim},
        {"images", set->image_count()},
        {"environments", envs}};
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("file:          %s\n", o.file.c_str());
  std::printf("embedder:      %s (%s)\n", set->embedder_name.c_str(),
              set->embedder_version.c_str());
  std::printf("data set:      %s\n", set->dataset.c_str());
  std::printf("dimension:     %d\n", set->dim);
  std::printf("images:        %lld in %zu environments\n",
              static_cast<long long>(set->image_count()), set->environments.size());
  std::printf("\n  %-16s %-18s %-8s %7s  %s\n", "environment", "phrase", "kind", "images",
              "aliases");
  for (const auto& e : set->environments) {
    std::string aliases;
    for (const auto& a : e.aliases) aliases += (aliases.empty() ? "" : ", ") + a;
    std::printf("  %-16s %-18s %-8s %7lld  %s\n", e.name.c_str(), e.phrase.c_str(),
                std::string(references::SceneKindName(e.kind)).c_str(),
                static_cast<long long>(e.embeddings.rows()), aliases.c_str());
  }
}

void RunAccuracy(const ReferencesOptions& o) {
  StatusOr<references::ReferenceSet> refs = references::LoadReferenceSet(o.file);
  if (!refs.ok()) Fail(refs.status());
  StatusOr<references::ReferenceSet> heldout = references::LoadReferenceSet(o.heldout);
  if (!heldout.ok()) Fail(heldout.status());
  std::printf("1-NN accuracy of %s (%lld images) against %s (%lld references), %s\n",
              heldout->dataset.c_str(), static_cast<long long>(heldout->image_count()),
              refs->dataset.c_str(), static_cast<long long>(refs->image_count()),
              refs->embedder_version.c_str());
  std::printf("  %-16s %10s %10s\n", "environment", "raw", "L2-normed");
  StatusOr<references::NearestNeighbourAccuracy> raw =
      references::EvaluateNearestNeighbour(*refs, *heldout, false);
  if (!raw.ok()) Fail(raw.status());
  references::NearestNeighbourAccuracy l2 =
      *references::EvaluateNearestNeighbour(*refs, *heldout, true);
  for (size_t i = 0; i < raw->environments.size(); ++i) {
    const auto& a = raw->environments[i];
    const auto& b = l2.environments[i];
    std::printf("  %-16s %9.1f%% %9.1f%%\n", a.name.c_str(), 100.0 * a.correct / a.images,
                100.0 * b.correct / b.images);
  }
  std::printf("  %-16s %9.1f%% %9.1f%%\n", "all", 100 * raw->accuracy(), 100 * l2.accuracy());
}

void AddPlacesOptions(CLI::App* sub, ReferencesOptions& o) {
  sub->add_option("--places365", o.places365,
                  "Places365 folder with categories_places365.txt and IO_places365.txt "
                  "(default: <shared>/places365 when present) to tag indoor/outdoor");
  sub->add_flag("--no-places365", o.no_places365, "Do not tag environments");
  sub->add_option("--dataset", o.dataset, "Data set name recorded in the file");
}

static CommandRegistration reg(Command("references").order, [](CLI::App& root) {
  auto o = std::make_shared<ReferencesOptions>();
  auto* refs = AddCommand(root, "references");
  refs->require_subcommand(1);

  auto* build =
      refs->add_subcommand("build", "Embed DIR/<environment>/*.jpg into a reference file");
  build->add_option("dir", o->dir, "Image folder, one sub-folder per environment")->required();
  build->add_option("-o,--output", o->output, "Reference file to write")->required();
  build->add_option("--embedder", o->embedder, "mobilenetv2, gist or an embedder .json config");
  build->add_option("--model", o->model, "ONNX model path for mobilenetv2 (default: shared data)");
  build->add_option("--threads", o->threads, "Worker threads (default: all cores)");
  build->add_option("--limit", o->limit, "At most N images per environment (default: all)");
  build->add_flag("--no-progress", o->no_progress, "No progress bar");
  AddPlacesOptions(build, *o);
  build->callback([o] { RunBuild(*o); });

  auto* import_cmd =
      refs->add_subcommand("import", "Make a reference file from .npy/.csv embeddings");
  import_cmd->add_option("embeddings", o->embeddings, ".npy (float32, 2-D) or .csv matrix")
      ->required();
  import_cmd->add_option("--labels", o->labels, "One environment name per row")->required();
  import_cmd->add_option("-o,--output", o->output, "Reference file to write")->required();
  import_cmd->add_option("--embedder-name", o->embedder_name, "What produced the vectors")
      ->required();
  import_cmd->add_option("--embedder-version", o->embedder_version, "Its exact version")
      ->required();
  AddPlacesOptions(import_cmd, *o);
  import_cmd->callback([o] { RunImport(*o); });

  auto* info = refs->add_subcommand("info", "Describe a reference file");
  info->add_option("file", o->file, "Reference file")->required();
  info->add_flag("--json", o->json, "Print JSON");
  info->callback([o] { RunInfo(*o); });

  auto* accuracy = refs->add_subcommand(
      "accuracy", "1-NN environment accuracy of a held-out reference file against references");
  accuracy->add_option("references", o->file, "Reference file")->required();
  accuracy->add_option("heldout", o->heldout, "Held-out file, same embedder")->required();
  accuracy->callback([o] { RunAccuracy(*o); });
});

}  // namespace
}  // namespace kenning::cli
