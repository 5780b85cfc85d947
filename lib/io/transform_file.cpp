#include "io/transform_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <span>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "io/admittance_file.hpp"
#include "io/detail/cache_rules.hpp"
#include "io/detail/layout_check.hpp"
#include "io/detail/spec_attributes.hpp"
#include "modes/limits.hpp"

namespace taifun::io {

namespace {

// {:.17g} with -0 printed as 0, as in the admittance key (io/admittance_file.cpp).
std::string num17(double x) { return fmt::format("{:.17g}", x == 0.0 ? 0.0 : x); }

// The fields a transform depends on (the identity fields of the admittance spec: mach and the
// basis), as root attributes beside the key text.
const std::vector<modes::SpecField<aero::AdmittanceSpec>>& identity_fields() {
  static const std::vector<modes::SpecField<aero::AdmittanceSpec>> f = [] {
    std::vector<modes::SpecField<aero::AdmittanceSpec>> out;
    for (const auto& x : aero::admittance_fields())
      if (x.role == modes::FieldRole::Identity) out.push_back(x);
    return out;
  }();
  return f;
}

constexpr const char* kKind = "kernel-transform";
constexpr const char* kFormGroups[2] = {"coarse", "fine"};

// The names of the transform cache (io/detail/cache_rules.hpp).
constexpr cache_detail::CacheNames kTransformNames{"transform-", "transform cache", "the transform",
                                                   "rebuilding it",
                                                   "TAIFUN kernel transform (compressed forms)"};

// The variables of one form group and their dimensions (schemas/kernel-transform.json), for
// io::check_dimensions: every extent against the length of its dimension's coordinate.
const std::vector<VariableDims>& form_layout() {
  static const std::vector<VariableDims> layout = {
      {"mode", {"mode"}},
      {"mode_col", {"mode_col"}},
      {"S", {"mode", "mode_col"}},
      {"D", {"mode", "mode_col"}},
      {"piece", {"piece"}},
      {"piece_mid", {"piece"}},
      {"piece_half", {"piece"}},
      {"piece_degree", {"piece"}},
      {"entry", {"entry"}},
      {"rank", {"rank"}},
      {"coefficient", {"coefficient"}},
      {"US", {"entry", "rank"}},
      {"W", {"rank", "coefficient"}},
  };
  return layout;
}

[[noreturn]] void bad(const File& f, const std::string& why) {
  throw Error(ErrorKind::Io, f.file_name(), why);
}

// The checksum of integer values: that of the same values as binary64 (exact below 2^53; the
// integers stored here are mode numbers, indices and Legendre degrees).
std::string int_checksum(std::span<const std::int64_t> v) {
  std::vector<double> d(v.begin(), v.end());
  return values_checksum(d);
}

std::span<const double> values(const RowMatrix& m) {
  return {m.data(), static_cast<std::size_t>(m.size())};
}

void write_form(const Group& root, const char* name, const aero::CompressedForm& c) {
  const Group g = root.create_group(name);
  g.set_string_attr("long_name",
                    fmt::format("{} compressed form of the kernels' Laplace transform (tolerance "
                                "{:g}; lib/aero/potential/compressed_transform.hpp)",
                                name, c.tolerance));
  g.set_double_attr("tolerance", c.tolerance);
  g.set_int_attr("max_rank", c.max_rank);
  g.set_double_attr("s_max", c.s_max);
  g.set_double_attr("kernel_norm", c.kernel_norm);
  g.set_double_attr("eps_h", c.eps_h);
  g.set_double_attr("eps_i", c.eps_i);
  g.set_int_attr("n_modes", c.n_modes);

  const int n = c.n_modes;
  const std::size_t nb = c.piece_mid.size();
  if (n < 1 || c.S.rows() != n || c.S.cols() != n || c.D.rows() != n || c.D.cols() != n || nb < 1 ||
      c.piece_half.size() != nb || c.piece_degree.size() != nb ||
      c.US.rows() != 2 * static_cast<Eigen::Index>(n) * n || c.US.cols() != c.W.rows())
    throw Error(ErrorKind::Internal, "write_transform",
                fmt::format("inconsistent {} form ({} modes, {} pieces, US {}x{}, W {}x{})", name,
                            n, nb, c.US.rows(), c.US.cols(), c.W.rows(), c.W.cols()));

  // Scales: mode numbers k = 1..n (as in the admittance file), indices for the others.
  std::vector<std::int64_t> idx(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) idx[static_cast<std::size_t>(k)] = k + 1;
  auto int_scale = [&](const char* dim, std::span<const std::int64_t> v, const char* long_name) {
    Dataset d = g.write_vector(dim, v, "1", long_name);
    d.make_scale(dim);
    d.set_string_attr("checksum", int_checksum(v));
    return d;
  };
  auto index_scale = [&](const char* dim, std::size_t len, const char* long_name) {
    std::vector<std::int64_t> v(len);
    for (std::size_t i = 0; i < len; ++i) v[i] = static_cast<std::int64_t>(i);
    return int_scale(dim, v, long_name);
  };
  const Dataset mode =
      int_scale("mode", idx, "Galerkin mode number k = (n-1) Nx + m of the row (test function)");
  const Dataset mode_col =
      int_scale("mode_col", idx,
                "Galerkin mode number k = (n-1) Nx + m of the column (mode whose motion acts)");
  const Dataset piece =
      index_scale("piece", nb, "piece of s between the kernels' non-analytic points, in order");
  const Dataset entry =
      index_scale("entry", static_cast<std::size_t>(c.US.rows()),
                  "kernel entry: H_jk (row-major, j*n + k), then I_jk (n*n + j*n + k)");
  const Dataset rank =
      index_scale("rank", static_cast<std::size_t>(c.W.rows()), "singular triplet kept");
  const Dataset coefficient = index_scale(
      "coefficient", static_cast<std::size_t>(c.W.cols()),
      "Legendre coefficient: piece b's degrees m = 0..D_b-1 after those of pieces 0..b-1");

  // Every matrix stored row-major (the file's C order) and checksummed in that order.
  auto matrix = [&](const char* dname, const RowMatrix& m, const Dataset& rows, const Dataset& cols,
                    const char* long_name) {
    const Dataset d = g.write_matrix(dname, m, "1", long_name);
    d.set_string_attr("checksum", values_checksum(values(m)));
    d.attach_scale(rows, 0);
    d.attach_scale(cols, 1);
  };
  auto vector = [&](const char* dname, const std::vector<double>& v, const char* long_name) {
    const Dataset d = g.write_vector(dname, std::span<const double>(v), "1", long_name);
    d.set_string_attr("checksum", values_checksum(v));
    d.attach_scale(piece, 0);
  };
  matrix("S", RowMatrix(c.S), mode, mode_col,
         "piston-theory stiffness matrix S_jk = (1/M) int psi_k,xi psi_j (thesis eq. 3.37)");
  matrix("D", RowMatrix(c.D), mode, mode_col,
         "piston-theory damping matrix D_jk = (1/M) int psi_k psi_j (thesis eq. 3.38)");
  vector("piece_mid", c.piece_mid, "midpoint of the piece in s = U t / a");
  vector("piece_half", c.piece_half, "half length h_b of the piece");
  std::vector<std::int64_t> deg(c.piece_degree.begin(), c.piece_degree.end());
  const Dataset dd = g.write_vector("piece_degree", std::span<const std::int64_t>(deg), "1",
                                    "Legendre degree D_b kept on the piece");
  dd.set_string_attr("checksum", int_checksum(deg));
  dd.attach_scale(piece, 0);
  matrix("US", c.US, entry, rank,
         "U_r Sigma_r of the truncated SVD of the kernels' Legendre coefficients");
  matrix("W", c.W, rank, coefficient, "V_r^T of the truncated SVD of the Legendre coefficients");
}

// "name=value" lines of a key text (the line without '=' is the admittance text's heading).
std::map<std::string, std::string> key_fields(const std::string& text) {
  std::map<std::string, std::string> m;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    if (const std::size_t eq = line.find('='); eq != std::string::npos)
      m.emplace(line.substr(0, eq), line.substr(eq + 1));
    start = end + 1;
  }
  return m;
}

aero::CompressedForm read_form(const File& f, const char* name, int n,
                               const std::string& tolerance_in_key) {
  const std::string gpath = std::string("/") + name;
  if (!f.exists(name)) bad(f, fmt::format("missing group '{}'", gpath));
  const Group g = f.open_group(name);
  for (const char* a :
       {"tolerance", "max_rank", "s_max", "kernel_norm", "eps_h", "eps_i", "n_modes"})
    if (!g.has_attr(a)) bad(f, fmt::format("group '{}': missing attribute '{}'", gpath, a));
  aero::CompressedForm c;
  const std::int64_t n_modes = g.int_attr("n_modes"), max_rank = g.int_attr("max_rank");
  if (n_modes != n)
    bad(f, fmt::format("group '{}': n_modes = {}, but nx*ny = {}", gpath, n_modes, n));
  if (max_rank < 0 || max_rank > 1000000)
    bad(f, fmt::format("group '{}': max_rank = {} out of range", gpath, max_rank));
  c.n_modes = n;
  c.max_rank = static_cast<int>(max_rank);
  c.tolerance = g.double_attr("tolerance");
  if (num17(c.tolerance) != tolerance_in_key)
    bad(f, fmt::format("group '{}': tolerance {} is not the {}_tolerance {} of cache_key_text",
                       gpath, num17(c.tolerance), name, tolerance_in_key));
  c.s_max = g.double_attr("s_max");
  c.kernel_norm = g.double_attr("kernel_norm");
  c.eps_h = g.double_attr("eps_h");
  c.eps_i = g.double_attr("eps_i");

  // Shapes against each other (every extent against its dimension's coordinate), then the
  // values against their checksums.
  for (const VariableDims& v : form_layout())
    if (!g.exists(v.name)) bad(f, fmt::format("missing dataset '{}/{}'", gpath, v.name));
  check_dimensions(g, form_layout());
  auto open = [&](const char* dname, int rank) {
    Dataset d = g.open_dataset(dname);
    if (d.rank() != rank)
      throw Error(ErrorKind::Io, d.where(), fmt::format("rank {}, expected {}", d.rank(), rank));
    if (!d.has_attr("checksum"))
      throw Error(ErrorKind::Io, d.where(),
                  fmt::format("no checksum attribute (required by {} schema version {})", kKind,
                              kTransformSchemaVersion));
    return d;
  };
  auto verify = [&](const Dataset& d, const std::string& got) {
    const std::string stored = d.string_attr("checksum");
    if (stored != got)
      throw Error(ErrorKind::Io, d.where(),
                  fmt::format("values do not match the stored checksum ({} stored, {} computed): "
                              "the file was damaged or altered",
                              stored, got));
  };
  auto doubles = [&](const char* dname) {
    const Dataset d = open(dname, 1);
    std::vector<double> v = d.read_doubles();
    verify(d, values_checksum(v));
    return v;
  };
  auto ints = [&](const char* dname) {
    const Dataset d = open(dname, 1);
    std::vector<std::int64_t> v = d.read_ints();
    verify(d, int_checksum(v));
    return v;
  };
  auto matrix = [&](const char* dname) {
    const Dataset d = open(dname, 2);
    RowMatrix m = d.read_matrix();
    verify(d, values_checksum(values(m)));
    return m;
  };
  // The scales: mode numbers 1..n, indices 0..len-1 (their lengths are the form's sizes).
  for (const char* s : {"mode", "mode_col"}) {
    const std::vector<std::int64_t> v = ints(s);
    bool numbers = v.size() == static_cast<std::size_t>(n);
    for (std::size_t k = 0; numbers && k < v.size(); ++k)
      numbers = v[k] == static_cast<std::int64_t>(k) + 1;
    if (!numbers)
      bad(f, fmt::format("dataset '{}/{}' does not hold the mode numbers 1..{}", gpath, s, n));
  }
  for (const char* s : {"piece", "entry", "rank", "coefficient"}) {
    const std::vector<std::int64_t> v = ints(s);
    for (std::size_t i = 0; i < v.size(); ++i)
      if (v[i] != static_cast<std::int64_t>(i))
        bad(f,
            fmt::format("dataset '{}/{}' does not hold the indices 0..{}", gpath, s, v.size() - 1));
  }
  c.S = matrix("S");
  c.D = matrix("D");
  c.piece_mid = doubles("piece_mid");
  c.piece_half = doubles("piece_half");
  for (const std::int64_t d : ints("piece_degree")) {
    if (d < 1 || d > 100000)
      bad(f, fmt::format("dataset '{}/piece_degree' holds the degree {} (expected 1..100000)",
                         gpath, d));
    c.piece_degree.push_back(static_cast<int>(d));
  }
  c.US = matrix("US");
  c.W = matrix("W");
  // Everything else the form must satisfy (sizes, ordered pieces, finite values), as the
  // transform that will use it checks it.
  try {
    const aero::CompressedTransform check(c);
  } catch (const Error& e) {
    bad(f, fmt::format("group '{}': inconsistent compressed form: {}", gpath, e.reason()));
  }
  return c;
}

}  // namespace

std::string transform_key_text(const aero::AdmittanceSpec& spec, const aero::AccuracyOptions& acc,
                               int points_per_piece) {
  const std::string kernels = cache_key_text(spec, acc);  // validates the spec
  // The rule of aero::KernelTransform's constructor.
  if (points_per_piece < 2)
    throw Error(ErrorKind::Input, "points_per_piece",
                fmt::format("must be >= 2 (got {})", points_per_piece));
  std::string t = fmt::format("kind={}\n", kKind);
  t += fmt::format("compression_algorithm_version={}\n", aero::kCompressionAlgorithmVersion);
  t += fmt::format("points_per_piece={}\n", points_per_piece);
  t += "coarse_tolerance=" + num17(aero::kCoarseTolerance) + "\n";
  t += "fine_tolerance=" + num17(aero::kFineTolerance) + "\n";
  return t + kernels;
}

std::string transform_key(const aero::AdmittanceSpec& spec, const aero::AccuracyOptions& acc,
                          int points_per_piece) {
  return fnv1a64_hex(transform_key_text(spec, acc, points_per_piece));
}

void write_transform(const Group& root, const aero::AdmittanceSpec& spec,
                     const aero::AccuracyOptions& acc, int points_per_piece,
                     const TransformForms& forms) {
  const std::string key_text = transform_key_text(spec, acc, points_per_piece);
  if (!root.has_attr("Conventions")) root.set_string_attr("Conventions", "CF-1.8");
  if (!root.has_attr("title"))
    root.set_string_attr("title", "TAIFUN kernel transform (compressed forms)");
  root.set_string_attr("taifun_file_kind", kKind);
  root.set_int_attr("taifun_schema_version", kTransformSchemaVersion);
  root.set_string_attr("cache_key", fnv1a64_hex(key_text));
  root.set_string_attr("cache_key_text", key_text);
  detail::write_spec_attributes(root, identity_fields(), spec);
  root.set_int_attr("points_per_piece", points_per_piece);
  root.set_int_attr("compression_algorithm_version", aero::kCompressionAlgorithmVersion);
  const int n = spec.size();
  if (forms.coarse.n_modes != n || forms.fine.n_modes != n)
    throw Error(ErrorKind::Internal, "write_transform",
                fmt::format("forms of {} and {} modes for {}x{} modes", forms.coarse.n_modes,
                            forms.fine.n_modes, spec.modes_x, spec.modes_y));
  // The key text names the two tolerances: forms of others would be entries that never read.
  if (forms.coarse.tolerance != aero::kCoarseTolerance ||
      forms.fine.tolerance != aero::kFineTolerance)
    throw Error(ErrorKind::Internal, "write_transform",
                fmt::format("forms of tolerance {} and {}, not {} and {}", forms.coarse.tolerance,
                            forms.fine.tolerance, aero::kCoarseTolerance, aero::kFineTolerance));
  write_form(root, kFormGroups[0], forms.coarse);
  write_form(root, kFormGroups[1], forms.fine);
}

TransformForms read_transform(const File& f, std::string* key_text) {
  auto need_attr = [&](const char* name) {
    if (!f.has_attr(name)) bad(f, fmt::format("missing attribute '{}'", name));
  };
  need_attr("taifun_file_kind");
  const std::string kind = f.string_attr("taifun_file_kind");
  if (kind != kKind)
    bad(f, fmt::format("not a TAIFUN kernel-transform file (taifun_file_kind = '{}')", kind));
  need_attr("taifun_schema_version");
  const std::int64_t version = f.int_attr("taifun_schema_version");
  if (version != kTransformSchemaVersion)
    bad(f, fmt::format("kernel-transform schema version {} is not supported (this build reads {})",
                       version, kTransformSchemaVersion));
  for (const char* a :
       {"cache_key", "cache_key_text", "points_per_piece", "compression_algorithm_version"})
    need_attr(a);
  aero::AdmittanceSpec sp;
  detail::read_spec_attributes(f, identity_fields(), sp, f.file_name());

  // The key text is what the forms were built for; the key its hash.
  const std::string text = f.string_attr("cache_key_text");
  const std::string stored_key = f.string_attr("cache_key"), key = fnv1a64_hex(text);
  if (stored_key != key)
    bad(f, fmt::format("cache_key {} does not match cache_key_text (hash {}): the file was "
                       "altered or damaged",
                       stored_key, key));
  const std::map<std::string, std::string> fields = key_fields(text);
  auto field = [&](const std::string& name) {
    const auto it = fields.find(name);
    if (it == fields.end()) bad(f, fmt::format("cache_key_text has no '{}='", name));
    return it->second;
  };
  if (field("kind") != kKind)
    bad(f, fmt::format("cache_key_text is of kind '{}', not '{}'", field("kind"), kKind));
  // The descriptive root attributes say what the key text says.
  std::vector<std::pair<std::string, std::string>> described;
  for (const auto& fl : identity_fields()) {
    if (modes::field_omitted(fl, sp)) {  // absent from the attributes: absent from the key text
      if (fields.count(fl.name))
        bad(f, fmt::format("cache_key_text has {}= but the file has no attribute {}", fl.name,
                           fl.name));
      continue;
    }
    described.emplace_back(fl.name, modes::field_text(fl, sp));
  }
  described.emplace_back("points_per_piece", std::to_string(f.int_attr("points_per_piece")));
  described.emplace_back("compression_algorithm_version",
                         std::to_string(f.int_attr("compression_algorithm_version")));
  for (const auto& [name, value] : described)
    if (field(name) != value)
      bad(f, fmt::format("attribute {} = {} but cache_key_text has {}={}", name, value, name,
                         field(name)));
  if (sp.modes_x < 1 || sp.modes_y < 1 || sp.modes_x > modes::kMaxStreamwiseModes ||
      sp.modes_y > modes::kMaxSpanwiseModes)
    bad(f, fmt::format("nx = {}, ny = {} out of range", sp.modes_x, sp.modes_y));
  const int n = sp.size();

  TransformForms forms;
  forms.coarse = read_form(f, kFormGroups[0], n, field("coarse_tolerance"));
  forms.fine = read_form(f, kFormGroups[1], n, field("fine_tolerance"));
  if (key_text) *key_text = text;
  return forms;
}

CacheEntry transform_cache_entry(const aero::AdmittanceSpec& spec, const aero::AccuracyOptions& acc,
                                 int points_per_piece, const CacheOptions& o) {
  std::string text = transform_key_text(spec, acc, points_per_piece);  // validates
  std::string key = fnv1a64_hex(text);
  return cache_detail::make_entry(std::move(text), std::move(key), o, kTransformNames);
}

std::optional<TransformForms> transform_cache_load(const CacheEntry& entry, const CacheOptions& o) {
  return cache_detail::load_entry<TransformForms>(
      entry, o, kTransformNames, [&](const std::string& path) {
        std::string text;
        TransformForms forms;
        {
          File f = File::open_read(path, "", false);
          forms = read_transform(f, &text);
        }
        // A verified file of other parameters (copied by hand, or a hash collision).
        if (text != entry.text)
          throw Error(ErrorKind::Io, path,
                      fmt::format("holds the transform of other parameters (key {}, wanted {})",
                                  fnv1a64_hex(text), entry.key));
        return forms;
      });
}

bool transform_cache_store(const CacheEntry& entry, const aero::AdmittanceSpec& spec,
                           const aero::AccuracyOptions& acc, int points_per_piece,
                           const TransformForms& forms, const CacheOptions& o) {
  return cache_detail::store_entry(entry, o, kTransformNames, [&](const Group& root) {
    write_transform(root, spec, acc, points_per_piece, forms);
  });
}

}  // namespace taifun::io
