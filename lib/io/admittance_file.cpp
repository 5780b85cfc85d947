#include "io/admittance_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "io/detail/layout_check.hpp"
#include "io/detail/spec_attributes.hpp"
#include "modes/limits.hpp"

namespace taifun::io {

namespace {

bool same_rel(double a, double b, double rel) {
  return a == b || std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b));
}

int resolved_steps(const aero::AdmittanceSpec& spec) {
  if (spec.nsteps != 0) return spec.nsteps;
  // Exactly the rule of aero::compute_admittance.
  const double smax = aero::admittance_memory_length(spec);
  if (!(spec.ds > 0.0)) throw Error(ErrorKind::Input, "admittance", "ds must be > 0");
  return static_cast<int>(std::ceil(smax / spec.ds * (1.0 - 1e-14)));
}

[[noreturn]] void bad(const File& f, const std::string& why) {
  throw Error(ErrorKind::Io, f.file_name(), why);
}

}  // namespace

std::string fnv1a64_hex(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ull;  // FNV offset basis
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;  // FNV prime
  }
  return fmt::format("{:016x}", h);
}

std::string values_checksum(std::span<const double> values) {
  std::uint64_t h = 14695981039346656037ull;
  for (const double v : values) {
    const auto u = std::bit_cast<std::uint64_t>(v);
    for (int b = 0; b < 64; b += 8) {
      h ^= (u >> b) & 0xffu;
      h *= 1099511628211ull;
    }
  }
  return fmt::format("fnv1a64:{:016x}", h);
}

namespace {
std::string canonical_text(const aero::AdmittanceSpec& spec, const aero::AccuracyOptions& acc,
                           int algorithm_version) {
  aero::AdmittanceSpec s = spec;
  s.nsteps = resolved_steps(spec);
  aero::validate(s);
  std::string t = "taifun admittance table\n";
  t += fmt::format("algorithm_version={}\n", algorithm_version);
  t += modes::fields_text(aero::admittance_fields(), s);
  t += modes::fields_text(aero::accuracy_fields(), acc);
  return t;
}
}  // namespace

std::string cache_key_text(const aero::AdmittanceSpec& spec, const aero::AccuracyOptions& acc) {
  return canonical_text(spec, acc, kAdmittanceAlgorithmVersion);
}

std::string cache_key(const aero::AdmittanceSpec& spec, const aero::AccuracyOptions& acc) {
  return fnv1a64_hex(cache_key_text(spec, acc));
}

void write_admittance_file(const Group& root, const aero::AdmittanceTable& t,
                           const aero::AccuracyOptions& acc, const std::string& input_file) {
  if (!input_file.empty()) root.set_string_attr("input_file", input_file);
  write_admittance(root, t, acc);
}

void write_admittance(const Group& root, const aero::AdmittanceTable& t,
                      const aero::AccuracyOptions& acc) {
  const aero::AdmittanceSpec& sp = t.spec;
  const int n = sp.modes_x * sp.modes_y, N = sp.nsteps;
  const std::size_t rows = static_cast<std::size_t>(N) + 1, nn = static_cast<std::size_t>(n) * n;
  if (N < 1 || t.s.size() != rows || t.H.size() != rows * nn || t.I.size() != rows * nn ||
      t.S.rows() != n || t.S.cols() != n || t.D.rows() != n || t.D.cols() != n)
    throw Error(ErrorKind::Internal, "write_admittance",
                fmt::format("inconsistent table ({}x{} modes, {} steps)", sp.modes_x, sp.modes_y, N));

  const std::string key_text = cache_key_text(sp, acc);
  if (!root.has_attr("Conventions")) root.set_string_attr("Conventions", "CF-1.8");
  if (!root.has_attr("title")) root.set_string_attr("title", "TAIFUN admittance functions");
  root.set_string_attr("taifun_file_kind", "admittance");
  root.set_int_attr("taifun_schema_version", kAdmittanceSchemaVersion);
  root.set_int_attr("algorithm_version", kAdmittanceAlgorithmVersion);
  root.set_string_attr("cache_key", fnv1a64_hex(key_text));
  root.set_string_attr("cache_key_text", key_text);
  detail::write_spec_attributes(root, aero::admittance_fields(), sp);
  root.set_double_attr("s_max", t.s_max);
  detail::write_spec_attributes(root, aero::accuracy_fields(), acc);

  Dataset s =
      root.write_vector("s", std::span<const double>(t.s), "1", "aerodynamic time s = U t / a");
  s.make_scale("s");
  s.set_string_attr("checksum", values_checksum(t.s));
  std::vector<std::int64_t> idx(static_cast<std::size_t>(n)), mm(idx.size()), nm(idx.size());
  for (int k = 0; k < n; ++k) {
    idx[static_cast<std::size_t>(k)] = k + 1;
    mm[static_cast<std::size_t>(k)] = k % sp.modes_x + 1;
    nm[static_cast<std::size_t>(k)] = k / sp.modes_x + 1;
  }
  Dataset mode = root.write_vector("mode", std::span<const std::int64_t>(idx), "1",
                                   "Galerkin mode number k = (n-1) Nx + m of the row (test "
                                   "function)");
  mode.make_scale("mode");
  Dataset mode_col = root.write_vector("mode_col", std::span<const std::int64_t>(idx), "1",
                                       "Galerkin mode number k = (n-1) Nx + m of the column "
                                       "(mode whose motion acts)");
  mode_col.make_scale("mode_col");
  Dataset dm = root.write_vector("mode_m", std::span<const std::int64_t>(mm), "1",
                                 "streamwise half-wave index m of mode k");
  Dataset dn = root.write_vector("mode_n", std::span<const std::int64_t>(nm), "1",
                                 "spanwise index n of mode k");
  dm.attach_scale(mode, 0);
  dn.attach_scale(mode, 0);

  const Dims cube{rows, static_cast<std::uint64_t>(n), static_cast<std::uint64_t>(n)};
  auto kernel = [&](const char* name, const std::vector<double>& v, const char* long_name) {
    Dataset d = root.write_array(name, std::span<const double>(v), cube, "1", long_name);
    d.set_string_attr("checksum", values_checksum(v));
    d.attach_scale(s, 0);
    d.attach_scale(mode, 1);
    d.attach_scale(mode_col, 2);
  };
  kernel("H", t.H,
         "memory kernel H_jk(s) of the generalized force (thesis eq. 3.36, 3.39): "
         "Q_j += int_0^s H_jk(s - sigma) q_k(sigma) dsigma");
  kernel("I", t.I,
         "memory kernel I_jk(s) of the generalized force (thesis eq. 3.36, 3.40): "
         "Q_j += int_0^s I_jk(s - sigma) dq_k/ds(sigma) dsigma");
  auto matrix = [&](const char* name, const Eigen::MatrixXd& m, const char* long_name) {
    Dataset d = root.write_matrix(name, m, "1", long_name);
    const RowMatrix rm = m;  // the row-major order of the file
    d.set_string_attr("checksum", values_checksum(std::span<const double>(
                                      rm.data(), static_cast<std::size_t>(rm.size()))));
    d.attach_scale(mode, 0);
    d.attach_scale(mode_col, 1);
  };
  matrix("S", t.S,
         "piston-theory stiffness matrix S_jk = (1/M) int psi_k,xi psi_j (thesis eq. 3.37): "
         "Q_j += S_jk q_k");
  matrix("D", t.D,
         "piston-theory damping matrix D_jk = (1/M) int psi_k psi_j (thesis eq. 3.38): "
         "Q_j += D_jk dq_k/ds");
}

aero::AdmittanceTable read_admittance(const File& f, AdmittanceFileInfo* info) {
  auto need_attr = [&](const char* name) {
    if (!f.has_attr(name)) bad(f, fmt::format("missing attribute '{}'", name));
  };
  need_attr("taifun_file_kind");
  const std::string kind = f.string_attr("taifun_file_kind");
  if (kind != "admittance")
    bad(f, fmt::format("not a TAIFUN admittance file (taifun_file_kind = '{}')", kind));
  need_attr("taifun_schema_version");
  const std::int64_t version = f.int_attr("taifun_schema_version");
  if (version != kAdmittanceSchemaVersion && version != 1)
    bad(f, fmt::format("admittance schema version {} is not supported (this build reads {})",
                       version, kAdmittanceSchemaVersion));
  for (const char* a : {"algorithm_version", "cache_key", "s_max"}) need_attr(a);

  aero::AdmittanceTable t;
  aero::AdmittanceSpec& sp = t.spec;
  detail::read_spec_attributes(f, aero::admittance_fields(), sp, f.file_name());
  if (sp.modes_x < 1 || sp.modes_y < 1 || sp.modes_x > modes::kMaxStreamwiseModes ||
      sp.modes_y > modes::kMaxSpanwiseModes || sp.nsteps < 1 || sp.nsteps > 100000000)
    bad(f, fmt::format("nx = {}, ny = {}, nsteps = {} out of range", sp.modes_x, sp.modes_y,
                       sp.nsteps));
  t.s_max = f.double_attr("s_max");
  aero::AccuracyOptions acc;
  detail::read_spec_attributes(f, aero::accuracy_fields(), acc, f.file_name());
  const int algorithm = static_cast<int>(f.int_attr("algorithm_version"));
  try {
    aero::validate(sp);
  } catch (const Error& e) {
    bad(f, fmt::format("invalid parameters: {}", e.what()));
  }
  if (!same_rel(t.s_max, aero::admittance_memory_length(sp), 1e-12))
    bad(f, fmt::format("s_max = {} does not equal the memory length of the spec, {}", t.s_max,
                       aero::admittance_memory_length(sp)));

  // The key, recomputed from the stored parameters with the stored algorithm version.
  const std::string stored_key = f.string_attr("cache_key");
  const std::string key = fnv1a64_hex(canonical_text(sp, acc, algorithm));
  if (stored_key != key)
    bad(f, fmt::format("cache_key {} does not match the stored parameters (recomputed {}): the "
                       "file was altered or damaged",
                       stored_key, key));

  // The datasets against each other (H and I of [s, mode, mode_col], ...), then against the
  // parameters.
  check_dimensions(f, admittance_layout());
  const int n = sp.modes_x * sp.modes_y;
  const std::uint64_t rows = static_cast<std::uint64_t>(sp.nsteps) + 1,
                      un = static_cast<std::uint64_t>(n);
  auto open = [&](const char* name, const Dims& dims) {
    if (!f.exists(name)) bad(f, fmt::format("missing dataset '{}'", name));
    Dataset d = f.open_dataset(name);
    const Dims got = d.dims();
    if (got != dims) {
      auto str = [](const Dims& x) {
        std::string s = "[";
        for (std::size_t i = 0; i < x.size(); ++i) s += (i ? ", " : "") + std::to_string(x[i]);
        return s + "]";
      };
      bad(f, fmt::format("dataset '{}' has dimensions {}, expected {} ({}x{} modes, {} steps)",
                         name, str(got), str(dims), sp.modes_x, sp.modes_y, sp.nsteps));
    }
    return d;
  };
  auto finite = [&](const char* name, const std::vector<double>& v) {
    const auto it = std::find_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); });
    if (it != v.end())
      bad(f, fmt::format("dataset '{}' holds a non-finite value at flat index {}", name,
                         it - v.begin()));
  };
  // Schema version 2: the values as written (bit rot, a truncated write, an edit of the
  // values by another program). Version 1 files have no checksums.
  const bool checksummed = version >= 2;
  auto verify = [&](const char* name, std::span<const double> v) {
    if (!checksummed) return;
    const Dataset d = f.open_dataset(name);
    if (!d.has_attr("checksum"))
      throw Error(ErrorKind::Io, f.file_name() + ":/" + name,
                  "no checksum attribute (required by admittance schema version 2)");
    const std::string stored = d.string_attr("checksum"), got = values_checksum(v);
    if (stored != got)
      throw Error(ErrorKind::Io, f.file_name() + ":/" + name,
                  fmt::format("values do not match the stored checksum ({} stored, {} computed): "
                              "the file was damaged or altered",
                              stored, got));
  };

  t.s = open("s", {rows}).read_doubles();
  verify("s", t.s);
  for (std::size_t i = 0; i < t.s.size(); ++i) {
    const double want = static_cast<double>(i) * sp.ds;
    if (!same_rel(t.s[i], want, 1e-12))
      bad(f, fmt::format("s[{}] = {} but i*ds = {}", i, t.s[i], want));
  }
  const std::vector<std::int64_t> mode = open("mode", {un}).read_ints();
  const std::vector<std::int64_t> mode_col = open("mode_col", {un}).read_ints();
  const std::vector<std::int64_t> mm = open("mode_m", {un}).read_ints();
  const std::vector<std::int64_t> mn = open("mode_n", {un}).read_ints();
  for (int k = 0; k < n; ++k) {
    const std::size_t u = static_cast<std::size_t>(k);
    if (mode[u] != k + 1 || mode_col[u] != k + 1 || mm[u] != k % sp.modes_x + 1 ||
        mn[u] != k / sp.modes_x + 1)
      bad(f, fmt::format("mode tables do not follow k = (n-1) Nx + m at k = {}", k + 1));
  }
  t.H = open("H", {rows, un, un}).read_doubles();
  finite("H", t.H);
  verify("H", t.H);
  t.I = open("I", {rows, un, un}).read_doubles();
  finite("I", t.I);
  verify("I", t.I);
  const RowMatrix S = open("S", {un, un}).read_matrix();
  const RowMatrix D = open("D", {un, un}).read_matrix();
  t.S = S;
  t.D = D;
  finite("S", std::vector<double>(S.data(), S.data() + S.size()));
  finite("D", std::vector<double>(D.data(), D.data() + D.size()));
  verify("S", std::span<const double>(S.data(), static_cast<std::size_t>(S.size())));
  verify("D", std::span<const double>(D.data(), static_cast<std::size_t>(D.size())));

  if (info) {
    info->accuracy = acc;
    info->cache_key = stored_key;
    info->algorithm_version = algorithm;
    info->checksummed = checksummed;
  }
  return t;
}

std::string describe_mismatch(const aero::AdmittanceSpec& wanted,
                              const aero::AdmittanceSpec& table) {
  return modes::fields_mismatch(aero::admittance_fields(), table, "the table", wanted, "the case");
}

}  // namespace taifun::io
