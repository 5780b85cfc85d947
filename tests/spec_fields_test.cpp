// The identity of a spec, stated once (modes/basis.hpp SpecField): every field of the
// admittance spec's list (and of the accuracy options') reaches the cache key text, the
// kernel transform's key, the file attributes (written and read back), the mismatch message
// and the in-memory transform key; and every listed field is an attribute of the schemas.
// A field added to the spec but not to its list does not compile (the static_assert beside
// the list, lib/aero/potential/admittance.cpp).
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <type_traits>
#include <variant>

#include "aero/potential/admittance.hpp"
#include "h5/hdf5.hpp"
#include "io/admittance_file.hpp"
#include "io/transform_file.hpp"
#include "modes/basis.hpp"

namespace {

using namespace taifun;

// A spec every field of which may move without leaving the valid range: a 3-D panel (so that
// modes_y may change), an explicit step count above s_max/ds.
aero::AdmittanceSpec base_spec() {
  aero::AdmittanceSpec s;
  s.mach = 2.0;
  s.aspect_ratio = 1.0;
  s.edges = modes::Edge::Pinned;
  s.modes_x = 3;
  s.modes_y = 2;
  s.ds = 0.05;
  s.nsteps = 60;  // s_max = 2: 40 steps needed
  return s;
}

// The spec with one field moved to another valid value.
template <class S>
S moved(const modes::SpecField<S>& f, S s) {
  std::visit(
      [&](auto m) {
        using T = std::remove_cvref_t<decltype(s.*m)>;
        if constexpr (std::is_same_v<T, double>)
          s.*m = s.*m * 1.25 + 0.125;
        else if constexpr (std::is_same_v<T, int>)
          s.*m += 1;
        else
          s.*m = s.*m == modes::Edge::Pinned ? modes::Edge::Clamped : modes::Edge::Pinned;
      },
      f.member);
  return s;
}

std::string read_text(const std::string& name) {
  const std::string path = std::string(TAIFUN_SOURCE_DIR) + "/schemas/" + name;
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The names of the "global_attributes" object of a schema (the root attributes of the file).
bool schema_has_root_attribute(const std::string& schema, const std::string& name) {
  const std::size_t begin = schema.find("\"global_attributes\"");
  const std::size_t end = schema.find("\"dimensions\"", begin);
  const std::size_t at = schema.find("\"" + name + "\": {", begin);
  return begin != std::string::npos && at != std::string::npos && at < end;
}

TEST(SpecFields, EveryListedFieldIsAnAttributeOfTheSchemas) {
  const std::string admittance = read_text("admittance.json");
  const std::string transform = read_text("kernel-transform.json");
  for (const auto& f : aero::admittance_fields()) {
    EXPECT_TRUE(schema_has_root_attribute(admittance, f.name)) << "admittance.json: " << f.name;
    if (f.role == modes::FieldRole::Identity) {
      EXPECT_TRUE(schema_has_root_attribute(transform, f.name))
          << "kernel-transform.json: " << f.name;
    }
  }
  for (const auto& f : aero::accuracy_fields())
    EXPECT_TRUE(schema_has_root_attribute(admittance, f.name)) << "admittance.json: " << f.name;
}

TEST(SpecFields, EveryFieldOfTheAdmittanceSpecChangesEveryKey) {
  const aero::AdmittanceSpec s = base_spec();
  const aero::AccuracyOptions acc;
  const std::string key = io::cache_key(s, acc), tkey = io::transform_key(s, acc, 8);
  const std::string identity = aero::admittance_identity(s);
  for (const auto& f : aero::admittance_fields()) {
    SCOPED_TRACE(f.name);
    const aero::AdmittanceSpec t = moved(f, s);
    const std::string text = io::cache_key_text(t, acc);
    EXPECT_NE(text.find(std::string(f.name) + "=" + modes::field_text(f, t) + "\n"),
              std::string::npos)
        << text;
    EXPECT_NE(io::cache_key(t, acc), key);
    EXPECT_NE(io::transform_key(t, acc, 8), tkey);
    const bool identity_field = f.role == modes::FieldRole::Identity;
    // The in-memory transform key (stability::TransformCache) and the mismatch message of a
    // given table follow the identity fields; a table of another resolution still serves.
    EXPECT_EQ(aero::admittance_identity(t) != identity, identity_field);
    const std::string diff = io::describe_mismatch(t, s);
    EXPECT_EQ(diff.empty(), !identity_field) << diff;
    if (identity_field) {
      EXPECT_NE(diff.find(f.label), std::string::npos) << diff;
    }
  }
  for (const auto& f : aero::accuracy_fields()) {
    SCOPED_TRACE(f.name);
    EXPECT_NE(io::cache_key(s, moved(f, acc)), key);
  }
}

TEST(SpecFields, EveryFieldIsWrittenAndReadBack) {
  aero::AdmittanceSpec s = base_spec();
  s.mach = 3.0;
  s.aspect_ratio = 0.5;
  s.edges = modes::Edge::Clamped;
  s.modes_x = 2;
  s.ds = 0.1;
  s.nsteps = 16;  // s_max = 1.5
  aero::AccuracyOptions acc;
  acc.min_points = 24;
  acc.points_per_radian = 0.7;
  acc.max_points = 1500;
  const aero::AdmittanceTable t = aero::compute_admittance(s, acc);
  const io::File f = io::File::create_in_memory();
  io::write_admittance(f, t, acc);
  io::AdmittanceFileInfo info;
  const aero::AdmittanceTable back = io::read_admittance(f, &info);
  for (const auto& fl : aero::admittance_fields())
    EXPECT_EQ(modes::field_text(fl, back.spec), modes::field_text(fl, t.spec)) << fl.name;
  for (const auto& fl : aero::accuracy_fields())
    EXPECT_EQ(modes::field_text(fl, info.accuracy), modes::field_text(fl, acc)) << fl.name;
}

TEST(SpecFields, FieldCountSeesEveryMember) {
  struct Two {
    int a;
    double b;
  };
  struct Derived : modes::Basis {
    double extra;
  };
  EXPECT_EQ(modes::field_count<Two>(), 2u);
  EXPECT_EQ(modes::field_count<modes::Basis>(), 6u);
  EXPECT_EQ(modes::field_count<Derived>(), 2u);  // the base and its own member
  EXPECT_EQ(modes::field_count<aero::AdmittanceSpec>(), 1u + 4u);
}

}  // namespace
