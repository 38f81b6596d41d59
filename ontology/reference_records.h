#ifndef KENNING_ONTOLOGY_REFERENCE_RECORDS_H_
#define KENNING_ONTOLOGY_REFERENCE_RECORDS_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace kenning::ontology {

//! One reference environment ("forest") with its images' visual embeddings
//! and the semantic embedding of its phrase.
struct ReferenceEnvironment {
  std::string name;
  std::string phrase;                  //!< what was embedded in the semantic space
  int64_t image_count = 0;             //!< rows of `visual`
  std::vector<float> visual;           //!< image_count × visual_dim, row-major
  std::vector<float> semantic;         //!< semantic_dim values (may be empty)
  std::vector<std::string> image_ids;  //!< optional, image_count entries when given

  friend bool operator==(const ReferenceEnvironment&, const ReferenceEnvironment&) = default;
};

//! The reference environments standing in for MIT Places. Saving a set makes
//! it the current one and makes each environment a concept of kind reference.
struct ReferenceSet {
  int64_t id = 0;
  std::string dataset;            //!< e.g. "scene15/train"
  std::string visual_embedder;    //!< name and version
  std::string semantic_embedder;  //!< name and version
  int64_t visual_dim = 0;
  int64_t semantic_dim = 0;
  std::vector<ReferenceEnvironment> environments;
  std::string created_by;
  std::string created_at;

  friend bool operator==(const ReferenceSet&, const ReferenceSet&) = default;
};

//! A kernel-width calibration (paper 3.2); the full report is kept as JSON.
struct CalibrationReport {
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

  friend bool operator==(const CalibrationReport&, const CalibrationReport&) = default;
};

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_REFERENCE_RECORDS_H_
