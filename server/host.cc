#include "server/host.h"

#include <filesystem>
#include <optional>

#include "base/paths.h"
#include "ontology/default_graph.h"
#include "ontology/postgres/postgres_store.h"
#include "ontology/store_location.h"
#include "reasoning/reference_adapter.h"
#include "reasoning/semantic_space.h"
#include "references/reference_builder.h"
#include "references/reference_set.h"
#include "vision/embedder_factory.h"
#include "wordvec/word_vectors.h"

namespace kenning::server {
namespace {

namespace fs = std::filesystem;

std::string EmbedderId(const vision::VisualEmbedder& e) { return e.name() + " " + e.version(); }

// `status` with what to do about it appended, unless its message says it.
Status WithFix(const Status& status, const std::string& fix) {
  if (status.message().find(fix.substr(0, fix.find(' '))) != std::string::npos) return status;
  return Status(status.code(), status.message() + "; " + fix);
}

// The store keeps reference sets in its own record type (and makes every
// environment a concept); these convert between that and the embeddings'.
ontology::ReferenceSetRecord ToStored(const references::ReferenceSet& set,
                                      const std::string& embedder, const std::string& semantic) {
  ontology::ReferenceSetRecord out;
  out.dataset = set.dataset;
  out.visual_embedder = embedder;
  out.semantic_embedder = semantic;
  out.visual_dim = set.dim;
  for (const references::ReferenceEnvironment& e : set.environments) {
    ontology::ReferenceEnvironmentRecord r;
    r.name = e.name;
    r.phrase = e.phrase;
    r.image_count = e.embeddings.rows();
    r.visual.assign(e.embeddings.data(), e.embeddings.data() + e.embeddings.size());
    r.image_ids = e.image_paths;
    out.environments.push_back(std::move(r));
  }
  return out;
}

references::ReferenceSet FromStored(const ontology::ReferenceSetRecord& set,
                                    const vision::VisualEmbedder& embedder) {
  references::ReferenceSet out;
  out.embedder_name = embedder.name();
  out.embedder_version = embedder.version();
  out.dataset = set.dataset;
  out.dim = static_cast<int>(set.visual_dim);
  for (const ontology::ReferenceEnvironmentRecord& r : set.environments) {
    references::ReferenceEnvironment e;
    e.name = r.name;
    e.phrase = r.phrase;
    e.embeddings = search::MatrixView(r.visual.data(), r.image_count, set.visual_dim);
    e.image_paths = r.image_ids;
    out.environments.push_back(std::move(e));
  }
  return out;
}

// A --references file, read and checked before the store opens so that a
// missing or damaged file leaves the store untouched; nullopt for a folder
// or none.
StatusOr<std::optional<references::ReferenceSet>> ReferenceFile(
    const HostOptions& o, const vision::VisualEmbedder& embedder) {
  const std::string& source = o.references;
  if (source.empty() || fs::is_directory(source)) return std::optional<references::ReferenceSet>();
  if (!fs::is_regular_file(source)) {
    return NotFoundError("--references '" + source +
                         "' is neither a reference file nor an image folder; check the path");
  }
  auto set = references::LoadReferenceSet(source);
  if (!set.ok()) {
    return WithFix(set.status().WithContext("--references " + source),
                   "rebuild it ('kenning references build' or 'import') or pass another file");
  }
  if (set->embedder_version != embedder.version()) {
    return InvalidArgumentError("--references " + source + " was embedded with '" +
                                set->embedder_version + "', not with this --embedder ('" +
                                embedder.version() + "'); rebuild it or pick that embedder");
  }
  return std::optional<references::ReferenceSet>(*std::move(set));
}

// The references to serve: the --references file (`file`, already read) or
// folder when given (and then saved in the store), else the set the store
// has, else the shared scene15 train split.
StatusOr<references::ReferenceSet> OpenReferences(const HostOptions& o, ontology::Store& store,
                                                  const vision::VisualEmbedder& embedder,
                                                  std::optional<references::ReferenceSet> file,
                                                  bool* save) {
  *save = file.has_value();
  if (file) return *std::move(file);
  std::string source = o.references;
  if (source.empty()) {
    auto stored = store.LoadReferenceSet();
    if (stored.ok() && stored->visual_embedder == EmbedderId(embedder)) {
      return FromStored(*stored, embedder);
    }
    auto shared = FindSharedData("datasets/scene15/train");
    if (!shared) {
      return NotFoundError(
          "no reference set: the store has none for embedder '" + embedder.name() +
          "' and the shared scene15 images are not at " + SharedDataPath().string() +
          "; pass --references DIR|FILE (an image folder with one subfolder per environment, or "
          "a .knref file) or set KENNING_SHARED");
    }
    source = shared->string();
  }
  *save = true;
  if (!fs::is_directory(source)) {
    return NotFoundError("--references '" + source +
                         "' is neither a reference file nor an image folder");
  }
  auto stored = store.LoadReferenceSet();
  const std::string dataset = fs::path(source).lexically_normal().string();
  if (stored.ok() && stored->visual_embedder == EmbedderId(embedder) &&
      stored->dataset == dataset) {
    *save = false;
    return FromStored(*stored, embedder);
  }
  if (o.log)
    std::fprintf(o.log, "kenning: embedding the reference images in %s (once)\n", source.c_str());
  references::ReferenceBuildOptions build;
  build.dataset = dataset;
  build.progress = o.log != nullptr;
  auto set = references::BuildReferenceSet(source, embedder, build);
  if (!set.ok()) return set.status().WithContext("--references " + source);
  return set;
}

}  // namespace

struct Host::Parts {
  std::unique_ptr<ontology::Store> store;
  std::unique_ptr<wordvec::WordVectors> vectors;
  std::unique_ptr<reasoning::SemanticSpace> semantic;
  std::unique_ptr<vision::VisualEmbedder> embedder;
  std::unique_ptr<reasoning::CompetenceService> service;
};

Host::Host() : parts_(std::make_unique<Parts>()) {}

Host::~Host() {
  Stop();
  if (api_) api_->state().fleet = nullptr;
  fleet_.reset();
  http_.reset();
  api_.reset();
}

ontology::Store& Host::store() { return *parts_->store; }

StatusOr<std::unique_ptr<Host>> Host::Start(const HostOptions& o) {
  std::unique_ptr<Host> host(new Host());
  Parts& p = *host->parts_;
  auto method = reasoning::MethodFromSpec(o.method);
  if (!method.ok()) return method.status().WithContext("--method");
  auto vectors = wordvec::WordVectors::Load(o.vectors);
  if (!vectors.ok()) {
    return vectors.status().WithContext("--vectors " + o.vectors +
                                        " (scripts/setup installs the default vectors)");
  }
  p.vectors = std::make_unique<wordvec::WordVectors>(*std::move(vectors));
  p.semantic = std::make_unique<reasoning::SemanticSpace>(*p.vectors);
  auto embedder = vision::MakeEmbedder(o.embedder);
  if (!embedder.ok()) {
    const StatusCode code = embedder.status().code();
    return WithFix(embedder.status().WithContext("--embedder " + o.embedder),
                   code == StatusCode::kNotFound   ? "check the path, or use --embedder gist"
                   : code == StatusCode::kDataLoss ? "re-download or re-export the model file"
                                                   : "fix the config (see "
                                                     "vision/models/mobilenetv2.json)");
  }
  p.embedder = *std::move(embedder);
  auto file = ReferenceFile(o, *p.embedder);
  if (!file.ok()) return file.status();
  ontology::EnablePostgresStores();
  auto store = ontology::OpenStoreAt({o.store_uri.empty() ? o.data_dir : "", o.store_uri});
  if (!store.ok()) {
    return store.status().WithContext(o.store_uri.empty() ? "--data " + o.data_dir : "--store");
  }
  p.store = *std::move(store);
  bool save = false;
  auto refs = OpenReferences(o, *p.store, *p.embedder, *std::move(file), &save);
  if (!refs.ok()) return refs.status();
  if (save) {
    auto saved = p.store->SaveReferenceSet(
        ToStored(*refs, EmbedderId(*p.embedder), p.semantic->version()), ontology::LocalOperator());
    if (!saved.ok()) return saved.status().WithContext("saving the reference set");
  }
  // The default knowledge graph, once per store (ontology/default_graph.h).
  ontology::DefaultGraphSources seed_sources;
  seed_sources.places365 = FindSharedData("places365");
  for (const references::ReferenceEnvironment& e : refs->environments)
    seed_sources.environments.push_back(e.name);
  auto seeded = ontology::SeedDefaultGraphOnce(*p.store, seed_sources);
  if (!seeded.ok()) return seeded.status().WithContext("seeding the default knowledge graph");
  if (*seeded && o.log) {
    std::fprintf(o.log,
                 "kenning: seeded the default knowledge graph (%lld concepts, %lld relations)\n",
                 static_cast<long long>((*seeded)->concepts_added),
                 static_cast<long long>((*seeded)->relations_added));
  }
  // Other writers of the store (replicas, the command line) are followed
  // from the audit head as it is before the service loads its state.
  auto head = p.store->AuditHeadSeq();
  if (!head.ok()) return head.status().WithContext("reading the audit head");
  auto signal = p.store->OpenChangeSignal();
  if (!signal.ok()) return signal.status().WithContext("listening for other replicas' changes");
  reasoning::ServiceOptions so;
  so.method = *method;
  so.references = reasoning::ToEnvironments(*refs);
  so.references_name = refs->dataset + " (" + std::to_string(refs->image_count()) + " images)";
  so.embedder = p.embedder->name() + " " + p.embedder->version();
  so.semantic = p.semantic.get();
  so.audit_assessments = false;  // the API batches them (server/audit_batcher.h)
  so.max_sessions = o.max_sessions;
  auto service = reasoning::CompetenceService::Create(*p.store, std::move(so));
  if (!service.ok()) return service.status();
  p.service = *std::move(service);

  if (o.create_admin_token) {
    auto tokens = p.store->ListTokens();
    if (!tokens.ok()) return tokens.status();
    if (tokens->empty()) {
      auto token =
          p.store->CreateToken("admin", ontology::Role::kAdmin, "", ontology::LocalOperator());
      if (!token.ok()) return token.status();
      host->admin_token_ = token->plaintext;
    }
  }

  ApiDeps deps;
  deps.store = p.store.get();
  deps.service = p.service.get();
  deps.embedder = p.embedder.get();
  deps.embedder_name = p.embedder->name() + " " + p.embedder->version();
  deps.vectors_info = o.vectors + " (" + p.semantic->version() + ")";
  deps.web_dir = o.web_dir;
  deps.openapi_path = o.openapi_path;
  deps.limits = o.api;
  // Every long-poll and event stream holds a connection thread: together
  // they may hold three quarters of them, the rest serve everything else.
  if (deps.limits.max_waits == 0) deps.limits.max_waits = DefaultMaxWaits(o.http.threads);
  host->api_ = std::make_unique<Api>(std::move(deps));
  Api* api = host->api_.get();
  host->fleet_ = std::make_unique<FleetSync>(api->state(), *std::move(signal), *head);
  api->state().fleet = host->fleet_.get();
  host->http_ = std::make_unique<HttpServer>(
      o.http, [api](const HttpRequest& request) { return api->Handle(request); });
  auto port = host->http_->Bind(o.host, o.port);
  if (!port.ok()) return port.status();
  host->port_ = *port;
  return host;
}

Status Host::Run() { return http_->Run(); }

void Host::Stop() {
  if (fleet_) fleet_->Stop();
  if (api_) api_->Shutdown();
  if (http_) http_->Stop();
}

}  // namespace kenning::server
