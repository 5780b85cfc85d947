#pragma once
// The admittance-table file: the potential-flow matrices S, D and memory kernels H(s), I(s) of
// one panel (lib/aero/potential/admittance.hpp) with every parameter that defines them
// (layout: schemas/admittance.json, docs/admittance.md). Written by taifun-admittance (-o) and
// by the admittance cache (io/admittance_cache.hpp); any TAIFUN run can read it back.
//
// Layout (self-describing, opens in h5py, xarray and ncdump):
//   s[s]                            scale, s_i = i ds, i = 0..nsteps
//   mode[mode], mode_col[mode_col]  scales, mode numbers k = (n-1) Nx + m (1-based); the
//                                   column scale is a second name for the same modes
//   mode_m[mode], mode_n[mode]      streamwise / spanwise index of mode k
//   H[s, mode, mode_col], I[s, mode, mode_col]   kernels, row j = test function, column k = mode
//   S[mode, mode_col], D[mode, mode_col]         piston-theory matrices
//   root attributes: taifun_file_kind = "admittance", taifun_schema_version, algorithm_version,
//   cache_key, cache_key_text, mach, aspect_ratio, edges, nx, ny, ds, nsteps, s_max,
//   min_points, points_per_radian, max_points (+ provenance and CF globals from the caller's
//   io::write_provenance; write_admittance adds Conventions/title when they are missing).
#include <cstdint>
#include <span>
#include <string>

#include "aero/potential/admittance.hpp"
#include "h5/hdf5.hpp"

namespace taifun::io {

// Version 2 adds the `checksum` attribute of s, H, I, S and D (files of version 1 are still
// read: AdmittanceFileInfo::checksummed = false).
inline constexpr int kAdmittanceSchemaVersion = 2;
// Version of the kernel algorithm (lib/aero/potential/admittance.cpp, correlation.cpp). Part of
// the cache key: bump it whenever a change of the kernel computation can change the values, so
// that cached tables of the old algorithm are never served again.
inline constexpr int kAdmittanceAlgorithmVersion = 1;

// The canonical text of the defining parameters, one "name=value" per line, numbers printed
// with {:.17g}:  algorithm_version, mach, aspect_ratio, edges, nx, ny, ds, nsteps (resolved:
// 0 means ceil(s_max/ds), exactly as aero::compute_admittance does), min_points,
// points_per_radian, max_points. AccuracyOptions::threads is not part of it (the values do not
// depend on it). Throws Error(Input) for a spec that aero::validate rejects.
std::string cache_key_text(const aero::AdmittanceSpec& spec, const aero::AccuracyOptions& acc);
// FNV-1a 64-bit hash of cache_key_text, 16 lower-case hex digits.
std::string cache_key(const aero::AdmittanceSpec& spec, const aero::AccuracyOptions& acc);
// FNV-1a 64-bit of arbitrary bytes as 16 hex digits (exposed for tests).
std::string fnv1a64_hex(std::string_view bytes);
// Checksum of stored values, "fnv1a64:" + 16 hex digits: FNV-1a 64 over the IEEE-754 binary64
// bytes of the values, least significant byte first, in row-major order (independent of the
// host's byte order and of the file's storage layout and filters). Any change of the values
// confined to one byte changes it; it is not a cryptographic hash (it detects damage and
// edits, not a forger who recomputes it).
std::string values_checksum(std::span<const double> values);

// Writes the table on `root` (normally the root group of a new file). `acc` are the options the
// table was computed with. Throws Error(Io) on HDF5 failures, Error(Internal) for an
// inconsistent table.
void write_admittance(const Group& root, const aero::AdmittanceTable& t,
                      const aero::AccuracyOptions& acc);
// The admittance file of taifun-admittance: write_admittance, with the input file the
// parameters came from as the attribute input_file (not written when empty: parameters from
// the command line).
void write_admittance_file(const Group& root, const aero::AdmittanceTable& t,
                           const aero::AccuracyOptions& acc, const std::string& input_file);

struct AdmittanceFileInfo {
  aero::AccuracyOptions accuracy;  // as stored (threads: the default)
  std::string cache_key;           // as stored (verified)
  int algorithm_version = 0;       // as stored (may differ from kAdmittanceAlgorithmVersion)
  // The values were verified against their stored checksums (schema version 2); false for a
  // file of schema version 1, written before checksums existed (the caller decides: the cache
  // recomputes such an entry, --admittance accepts it with a warning).
  bool checksummed = false;
};

// Reads and verifies a table: kind, schema version, dimensions consistent with each other and
// with nx*ny and nsteps, s_i = i ds, the stored cache_key equal to the key recomputed from the
// stored parameters, finite values, and (schema version 2) the values of s, H, I, S and D equal
// to their `checksum` attributes. Anything else: Error(Io, "<file>", "<what is wrong>"), a
// checksum failure as Error(Io, "<file>:/H", "values do not match the stored checksum ...").
aero::AdmittanceTable read_admittance(const File& f, AdmittanceFileInfo* info = nullptr);

// "" when a table computed for `table` serves a run that wants `wanted` (same Mach number to
// 1e-12 relative, aspect ratio, edges, nx, ny; ds and nsteps may differ: the run interpolates),
// else the differences, e.g. "Mach number 1.2 in the table, 1.35 in the case; modes 12x1 in the
// table, 6x1 in the case".
std::string describe_mismatch(const aero::AdmittanceSpec& wanted,
                              const aero::AdmittanceSpec& table);

}  // namespace taifun::io
