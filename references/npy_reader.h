#ifndef KENNING_REFERENCES_NPY_READER_H_
#define KENNING_REFERENCES_NPY_READER_H_

#include <filesystem>

#include "base/status_or.h"
#include "search/types.h"

namespace kenning::references {

//! Reads a NumPy .npy file holding a 2-D little-endian float32 array in C
//! order (numpy.save of an (n, d) float32 array): format versions 1.0–3.0.
//! InvalidArgument for another dtype, rank or Fortran order (with what was
//! found and how to convert: `a.astype('<f4')`, `np.ascontiguousarray`);
//! DataLoss when truncated; NotFound when missing.
StatusOr<search::Matrix> ReadNpyFloat32(const std::filesystem::path& path);

//! Writes a matrix as a version 1.0 .npy file ('<f4', C order).
Status WriteNpyFloat32(const search::Matrix& m, const std::filesystem::path& path);

}  // namespace kenning::references

#endif  // KENNING_REFERENCES_NPY_READER_H_
