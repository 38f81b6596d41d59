#ifndef KENNING_ONTOLOGY_REFERENCE_RECORDS_H_
#define KENNING_ONTOLOGY_REFERENCE_RECORDS_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace kenning::ontology {

//! One reference environment ("forest") with its images' visual embeddings
//! and the semantic embedding of its phrase.
struct ReferenceEnvironmentRecord {
  std::string name;
  std::string phrase;                  //!< what was embedded in the semantic space
  int64_t image_count = 0;             //!< rows of `visual`
  std::vector<float> visual;           //!< image_count × visual_dim, row-major
  std::vector<float> semantic;         //!< semantic_dim values (may be empty)
  std::vector<std::string> image_ids;  //!< optional, image_count entries when given

  friend bool operator==(const ReferenceEnvironmentRecord&,
                         const ReferenceEnvironmentRecord&) = default;
};

//! The reference environments standing in for MIT Places, as the store keeps
//! them (a references/ ReferenceSet is the same set as the file and the search
//! read it; server/host.cc converts between the two). Saving a set makes
//! it the current one and makes each environment a concept of kind reference.
struct ReferenceSetRecord {
  int64_t id = 0;
  std::string dataset;            //!< e.g. "scene15/train"
  std::string visual_embedder;    //!< name and version
  std::string semantic_embedder;  //!< name and version
  int64_t visual_dim = 0;
  int64_t semantic_dim = 0;
  std::vector<ReferenceEnvironmentRecord> environments;
  std::string created_by;
  std::string created_at;

  friend bool operator==(const ReferenceSetRecord&, const ReferenceSetRecord&) = default;
};

//! A kernel-width calibration (paper 3.2) as the store keeps it; the full
//! report (search/ CalibrationReport) is kept as JSON.
struct CalibrationRecord {
  int64_t id = 0;
  std::string space;     //!< "visual" / "semantic"
  std::string embedder;  //!< name and version
  std::string dataset;
  int64_t n = 0;        //!< reference images used
  double s_star = 0.0;  //!< the kernel width S*
  double mean_distance = 0.0;
  std::string report_json = "{}";  //!< everything else (quantiles, method, ...)
  std::string created_by;
  std::string created_at;

  friend bool operator==(const CalibrationRecord&, const CalibrationRecord&) = default;
};

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_REFERENCE_RECORDS_H_
