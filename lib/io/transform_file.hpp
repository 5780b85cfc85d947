#pragma once
// The kernel-transform file: the two compressed forms of one panel's kernel transform
// (aero::CompressedForm, lib/aero/potential/compressed_transform.hpp: the p-method's table,
// the frequency-domain counterpart of the admittance table) with every parameter that defines
// them (layout: schemas/kernel-transform.json, docs/boundary.md "The transform cache"). Written
// and read by the transform cache below, which keeps them next to the admittance tables so
// that a taifun-boundary run in a new process evaluates no kernel (the cold start).
//
// Layout (self-describing, opens in h5py, xarray and ncdump), one group per form, /coarse and
// /fine, each with
//   S[mode, mode_col], D[mode, mode_col]     piston-theory matrices
//   piece_mid[piece], piece_half[piece], piece_degree[piece]
//   US[entry, rank]                          U_r Sigma_r (entry = H entries row-major, then I)
//   W[rank, coefficient]                     V_r^T
//   attributes tolerance, max_rank, s_max, kernel_norm, eps_h, eps_i, n_modes
// every dataset with a `checksum` attribute (io::values_checksum, row-major values); root
// attributes taifun_file_kind = "kernel-transform", taifun_schema_version, cache_key,
// cache_key_text, mach, aspect_ratio, edges, nx, ny, points_per_piece,
// compression_algorithm_version (+ provenance and CF globals).
#include <optional>
#include <string>

#include "aero/potential/admittance.hpp"
#include "aero/potential/compressed_transform.hpp"
#include "io/admittance_cache.hpp"
#include "h5/hdf5.hpp"

namespace taifun::io {

inline constexpr int kTransformSchemaVersion = 1;

// The two forms of one transform (coarse: aero::kCoarseTolerance, fine: aero::kFineTolerance).
struct TransformForms {
  aero::CompressedForm coarse, fine;
};

// The canonical text of the defining parameters: "kind=kernel-transform",
// "compression_algorithm_version=<aero::kCompressionAlgorithmVersion>",
// "points_per_piece=<n>", "coarse_tolerance=<{:.17g}>", "fine_tolerance=<{:.17g}>", one per line,
// then cache_key_text(spec, acc) (which carries the kernels' algorithm version). Throws
// Error(Input) for a spec that aero::validate rejects.
std::string transform_key_text(const aero::AdmittanceSpec& spec, const aero::AccuracyOptions& acc,
                               int points_per_piece);
// FNV-1a 64 hash of transform_key_text, 16 hex digits.
std::string transform_key(const aero::AdmittanceSpec& spec, const aero::AccuracyOptions& acc,
                          int points_per_piece);

// Writes both forms on `root` (the root group of a new file). Error(Io) on HDF5 failures.
void write_transform(const Group& root, const aero::AdmittanceSpec& spec,
                     const aero::AccuracyOptions& acc, int points_per_piece,
                     const TransformForms& forms);

// Reads and verifies a file: kind, schema version, the stored cache_key equal to the hash of
// the stored cache_key_text, every checksum, sizes consistent (as aero::CompressedTransform's
// constructor checks them). Anything else: Error(Io, "<file>", "<what is wrong>"), a checksum
// failure as Error(Io, "<file>:/coarse/US", "values do not match the stored checksum ...").
// `key_text` (if given) receives the stored cache_key_text.
TransformForms read_transform(const File& f, std::string* key_text = nullptr);

// The transform cache: <cache_dir(o)>/transform-<transform_key>.h5, with the admittance cache's
// rules (io/admittance_cache.hpp): directory created 0700 and refused when not ours or group-
// or world-writable; entries private (0600), written atomically; a symbolic link or special
// file is never followed (a miss with a warning, replaced); a corrupt, truncated or mismatching
// entry is a warning and a miss; a failure to store is a warning.
CacheEntry transform_cache_entry(const aero::AdmittanceSpec& spec, const aero::AccuracyOptions& acc,
                                 int points_per_piece, const CacheOptions& o);
std::optional<TransformForms> transform_cache_load(const CacheEntry& entry, const CacheOptions& o);
bool transform_cache_store(const CacheEntry& entry, const aero::AdmittanceSpec& spec,
                           const aero::AccuracyOptions& acc, int points_per_piece,
                           const TransformForms& forms, const CacheOptions& o);

}  // namespace taifun::io
