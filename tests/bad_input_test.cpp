// Bad library entries and damaged baked files give one clear error and no crash, no output.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <vector>

#include <zstd.h>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/checksums.h"
#include "brdfbake/file_layout.h"
#include "brdfbake/random.h"
#include "brdfbake/section_filter.h"
#include "brdfbake/slice_half.h"
#include "brdfbake/compiler/bake.h"
#include "brdfbake/compiler/merl_file.h"
#include "brdfbake/models/merl.h"
#include "output/baked_file_writer.h"
#include "tree/quadtree_builder.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

std::string load_error(const std::string& json) {
  TempDir dir;
  const std::string lib = dir.path("library.json");
  write_text(lib, json);
  try {
    compiler::load_material_library(lib, {});
  } catch (const compiler::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(BadLibrary, EachKindOfBadEntryIsAnErrorNamingTheEntryAndTheProblem) {
  struct Case {
    std::string json, must_mention;
  };
  const std::vector<Case> cases = {
      {R"({"materials": [{"name": "a", "model": "phong2"}]})", "unknown model 'phong2'"},
      {R"({"materials": [{"name": "a", "model": "ward", "params": {"rho_d": 0.1, "alpha": 0.2}}]})", "unknown parameter of model 'ward' 'alpha'"},
      {R"({"materials": [{"name": "a", "model": "ward", "params": {"alpha_x": -1}}]})", "'alpha_x' = -1 is out of range"},
      {R"({"materials": [{"name": "a", "model": "lambert", "params": {"albedo": 1.5}}]})", "'albedo' = 1.5 is out of range"},
      {R"({"materials": [{"name": "a", "model": "lambert"}, {"name": "a", "model": "blinn"}]})", "materials[1] 'a': duplicate material name"},
      {R"({"materials": [{"name": "t", "model": "merl", "file": "missing.binary"}]})", "cannot open measured file"},
      {R"({"materials": [{"name": "a", "model": "ward", "params": {"variant": "dur"}}]})", "'variant' = 'dur' is not one of"},
      {R"({"materials": [{"name": "a", "model": "cook_torrance", "params": {"n": 1.5, "f0": 0.04}}]})", "either 'n' or 'f0'"},
      {R"({"materials": [{"name": "a", "model": "lambert", "slices": 0}]})", "'slices'"},
      {R"({"materials": [{"name": "a", "model": "lambert", "colour": 1}]})", "unknown key 'colour'"},
      {R"({"materials": [{"model": "lambert"}]})", "materials[0]: entry needs a non-empty string 'name'"},
      {R"({"materials": [{"name": "a", "model": "lambert", "params": {"albedo": "x"}}]})", "must be a number"},
      // A key given as null is given: not the default (flexbuffers reads absent keys as null).
      {R"({"materials": [{"name": "a", "model": "lambert", "params": {"albedo": null}}]})", "'albedo' must be a number"},
      {R"({"materials": [{"name": "a", "model": "lambert", "slices": null}]})", "'slices' must be a number"},
      {R"({"materials": [{"name": "t", "model": "merl", "file": null}]})", "parameter 'file' must be a string"},
      {R"({"materials": [ {"name": "a", "model": "lambert" ]})", "invalid JSON"},
      {R"({"materials": []})", "'materials' is empty"},
      {R"({"materials": [{"name": "w", "model": "ward", "disk_map": "projected"}]})", "unbounded at the horizon"},
      {R"({"materials": [{"name": "l", "model": "lafortune", "params": {"lobes": [{"cx": 3, "cz": 1, "n": 40, "rho_s": 1}]}}]})",
       "materials[0] 'l': lobes[0]: rho_s · max(|cx|, |cy|, |cz|)^n = 1 · 3^40 = 1.21577e+19 is too large (at most 1e12)"},
      // rho_s 0 does not excuse a power that overflows (0 · inf is NaN, once "-nan is too large").
      {R"({"materials": [{"name": "l", "model": "lafortune", "params": {"lobes": [{"cx": 3, "cz": 1, "n": 1000, "rho_s": 0}]}}]})",
       "materials[0] 'l': lobes[0]: rho_s · max(|cx|, |cy|, |cz|)^n = 0 · 3^1000 overflows (at most 1e12)"},
  };
  for (const Case& c : cases) {
    const std::string e = load_error(c.json);
    EXPECT_NE(e.find(c.must_mention), std::string::npos) << "input: " << c.json << "\nerror: " << e;
    EXPECT_NE(e.find("library.json"), std::string::npos) << "the error names the file: " << e;
  }
}

TEST(BadLibrary, WrongMerlSizeIsAnError) {
  TempDir dir;
  write_text(dir.path("short.binary"), std::string(1000, '\0'));
  write_text(dir.path("library.json"), R"({"materials": [{"name": "t", "model": "merl", "file": "short.binary"}]})");
  try {
    compiler::load_material_library(dir.path("library.json"), {});
    FAIL() << "no error";
  } catch (const compiler::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has 1000 bytes, a MERL file has 34992012"), std::string::npos) << e.what();
  }
}

// A NaN, an infinity or a value beyond float range in the table is an error naming the entry
// and its bin, not a bin silently baked as something else.
TEST(BadLibrary, NonFiniteOrHugeMerlValueIsAnErrorNamingTheBin) {
  TempDir dir;
  const std::size_t entry = models::kMerlChannelSize + models::merl_offset(3, 20, 45);  // green
  for (const double bad : {std::nan(""), HUGE_VAL, 1e300}) {
    std::vector<double> table(3 * models::kMerlChannelSize, 100.0);
    table[entry] = bad;
    compiler::write_merl_file(dir.path("bad.binary"), table);
    write_text(dir.path("library.json"), R"({"materials": [{"name": "t", "model": "merl", "file": "bad.binary"}]})");
    try {
      compiler::load_material_library(dir.path("library.json"), {});
      FAIL() << "no error for " << bad;
    } catch (const compiler::InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("bad.binary"), std::string::npos) << what;
      EXPECT_NE(what.find("at entry " + std::to_string(entry) + " (green, theta_h bin 3, theta_d bin 20, phi_d bin 45)"), std::string::npos) << what;
      EXPECT_NE(what.find(bad == 1e300 ? "too large" : "non-finite"), std::string::npos) << what;
    }
  }
}

TEST(BadBakedFile, EveryTruncationAndManyCorruptionsAreRejectedCleanly) {
  TempDir dir;
  const std::string path = bake_json(dir, library_json({analytic_catalogue()[0].json, analytic_catalogue()[2].json}, R"({"slices": 4})"));
  const std::string bytes = read_bytes(path);
  const std::string cut = dir.path("cut.brdfbake");
  Library lib;
  std::string error;
  ASSERT_TRUE(lib.open(path, &error)) << error;
  // Every cut but the full length fails (step over long files to keep the test fast).
  const std::size_t step = std::max<std::size_t>(1, bytes.size() / 3000);
  for (std::size_t n = 0; n < bytes.size(); n += step) {
    write_text(cut, bytes.substr(0, n));
    EXPECT_FALSE(lib.open(cut, &error)) << "cut at " << n;
    EXPECT_NE(error.find("cut.brdfbake"), std::string::npos) << error;
  }
  // Flipped bytes: open either fails with a message or yields a file that still samples finitely.
  for (std::size_t i = 0; i < bytes.size(); i += std::max<std::size_t>(1, bytes.size() / 2000)) {
    std::string damaged = bytes;
    damaged[i] = char(damaged[i] ^ 0x5a);
    write_text(cut, damaged);
    if (!lib.open(cut, &error)) {
      EXPECT_FALSE(error.empty());
      continue;
    }
    for (std::size_t k = 0; k < lib.size(); ++k) {
      const BsdfSample s = lib.material(k).sample(incident(35), 0.3f, 0.6f);
      if (s.ok()) {
        EXPECT_TRUE(std::isfinite(s.pdf) && std::isfinite(s.weight.r));
      }
    }
  }
  EXPECT_FALSE(lib.open(dir.path("does-not-exist"), &error));
  EXPECT_NE(error.find("does-not-exist"), std::string::npos);
}

// `bytes` (a sound file) with its directory rebuilt by hand as `format_version`, entry i's
// section placed by place(i, &offset, &size), and its checksum made for the change, so that only the runtime's
// bounds checks stand between the entry and a read outside the file.
template <class Place>
std::string with_sections_placed(const std::string& bytes, Place&& place, std::uint32_t format_version = kFormatVersion) {
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
  const std::uint64_t directory_size = flatbuffers::GetPrefixedSize(data) + sizeof(flatbuffers::uoffset_t);
  const fb::Library* lib = fb::GetSizePrefixedLibrary(data);
  flatbuffers::FlatBufferBuilder b;
  fb::DirectoryChecksum sum(format_version, lib->generator()->str(), lib->sections_size());
  std::vector<flatbuffers::Offset<fb::MaterialEntry>> entries;
  for (flatbuffers::uoffset_t i = 0; i < lib->materials()->size(); ++i) {
    const fb::MaterialEntry* e = lib->materials()->Get(i);
    std::uint64_t offset = e->section_offset(), size = e->section_size();
    place(i, &offset, &size);
    sum.add_entry(e->name()->str(), e->model(), e->content_hash(), e->compression(), e->raw_size(), offset, size, e->section_checksum(),
                  e->bake_key(), e->measured_table());
    entries.push_back(fb::CreateMaterialEntry(b, b.CreateString(e->name()->str()), e->model(), e->content_hash(), e->compression(),
                                              e->raw_size(), e->bake_key(), e->section_checksum(), offset, size, e->measured_table()));
  }
  const auto root = fb::CreateLibrary(b, format_version, b.CreateString(lib->generator()->str()), b.CreateVector(entries),
                                      sum.digest(), lib->sections_size());  // (the files here hold no measured table)
  fb::FinishSizePrefixedLibraryBuffer(b, root);
  std::string out(reinterpret_cast<const char*>(b.GetBufferPointer()), b.GetSize());
  out.resize(std::size_t(fb::section_area_start(out.size())), '\0');
  return out + bytes.substr(std::size_t(fb::section_area_start(directory_size)));
}

// A directory entry whose section is misaligned, starts past the section area, or runs past
// its end is refused at open, naming the material, even with the directory's checksum sound.
TEST(BadBakedFile, ASectionPlacedOutsideTheFileOrMisalignedIsRejectedNamingIt) {
  TempDir dir;
  const std::string path = bake_json(dir, library_json({analytic_catalogue()[0].json, analytic_catalogue()[2].json}, R"({"slices": 4})"));
  const std::string bytes = read_bytes(path);
  const std::string placed = dir.path("placed.brdfbake");
  Library lib;
  std::string error;
  write_text(placed, with_sections_placed(bytes, [](flatbuffers::uoffset_t, std::uint64_t*, std::uint64_t*) {}));
  ASSERT_TRUE(lib.open(placed, &error)) << "the rebuilt directory itself is sound: " << error;
  const std::uint64_t area = flatbuffers::GetSizePrefixedRoot<fb::Library>(bytes.data())->sections_size();
  const std::string second = flatbuffers::GetSizePrefixedRoot<fb::Library>(bytes.data())->materials()->Get(1)->name()->str();
  const std::vector<std::pair<const char*, std::function<void(std::uint64_t*, std::uint64_t*)>>> cases = {
      {"misaligned", [](std::uint64_t* o, std::uint64_t*) { *o += 8; }},
      {"past the area", [&](std::uint64_t* o, std::uint64_t*) { *o = fb::align_section(area + 1); }},
      {"running past its end", [&](std::uint64_t*, std::uint64_t* n) { *n = area; }},
      {"of a size that wraps", [](std::uint64_t*, std::uint64_t* n) { *n = ~std::uint64_t(0) - 7; }},
  };
  for (const auto& [what, change] : cases) {
    write_text(placed, with_sections_placed(bytes, [&](flatbuffers::uoffset_t i, std::uint64_t* o, std::uint64_t* n) {
                 if (i == 1) change(o, n);
               }));
    EXPECT_FALSE(lib.open(placed, &error)) << what;
    EXPECT_NE(error.find("'" + second + "': section out of the file's bounds or misaligned"), std::string::npos) << what << ": " << error;
  }
  // A file of the format before (sections inside the directory) is named as such, not as damaged.
  write_text(placed, with_sections_placed(bytes, [](flatbuffers::uoffset_t, std::uint64_t*, std::uint64_t*) {}, kFormatVersion - 1));
  EXPECT_FALSE(lib.open(placed, &error));
  EXPECT_NE(error.find("format version " + std::to_string(kFormatVersion - 1) + ", this runtime reads version " + std::to_string(kFormatVersion)),
            std::string::npos) << error;
}

// A file whose only material is `section`, as the writer lays it out (its checksums made for
// it, so that the runtime's deeper checks judge it): uncompressed, or the bytes of a zstd frame
// of a section `raw_size` long once inflated.
void write_single_section_file(const std::string& path, const Material& m, const std::vector<std::uint8_t>& section,
                               fb::Compression compression = fb::Compression::none, std::size_t raw_size = 0) {
  compiler::MaterialSection s;
  s.name = std::string(m.name());
  s.model = m.model();
  s.content_hash = m.content_hash();
  s.compressed = compression == fb::Compression::zstd;
  s.raw_size = s.compressed ? raw_size : section.size();
  s.bytes = section;
  compiler::write_library_file(path, {std::move(s)});  // its checksums made for the damage
}

// A file whose only material is m with `filtered` (a section through fb::filter_section) as
// its zstd frame, as the writer compresses it.
void write_compressed_section_file(const std::string& path, const Material& m, const std::vector<std::uint8_t>& filtered) {
  std::vector<std::uint8_t> frame(ZSTD_compressBound(filtered.size()));
  const std::size_t n = ZSTD_compress(frame.data(), frame.size(), filtered.data(), filtered.size(), 3);
  ASSERT_FALSE(ZSTD_isError(n));
  frame.resize(n);
  write_single_section_file(path, m, frame, fb::Compression::zstd, filtered.size());
}

// Bakes one material (its library entry, with the library's `defaults`) in `dir` and opens the
// file into *lib.
void open_baked(const TempDir& dir, const std::string& material, const std::string& defaults, Library* lib) {
  std::string error;
  ASSERT_TRUE(lib->open(bake_json(dir, library_json({material}, defaults)), &error)) << error;
}

// A file holding only a copy of m's section, changed in place by change(fb::MaterialData*).
template <class Change>
void write_tampered_copy(const std::string& path, const Material& m, Change&& change) {
  std::vector<std::uint8_t> copy(m.section_data(), m.section_data() + m.section_size());
  change(flatbuffers::GetMutableRoot<fb::MaterialData>(copy.data()));
  write_single_section_file(path, m, copy);
}

// The error that opening a tampered copy of m gives (the open must fail), written into dir.
template <class Change>
std::string tampered_open_error(const TempDir& dir, const Material& m, Change&& change) {
  const std::string path = dir.path("tampered.brdfbake");
  write_tampered_copy(path, m, change);
  Library t;
  std::string error;
  EXPECT_FALSE(t.open(path, &error));
  return error;
}

// Damage behind a sound zstd frame: bytes flipped in a section after the filter and before
// compression, so that the runtime's restore walks damaged trees (links, rectangle and bound
// residuals, the planes). The open then fails with a message naming the file, or the material
// samples finitely. An anisotropic material (half and whole slices, the slices below at
// phi_slices back) and an isotropic one.
TEST(BadBakedFile, DamageInsideACompressedSectionIsRejectedOrSamplesFinitely) {
  TempDir dir;
  auto lib = open_library(bake_json(dir, library_json({analytic_catalogue()[4].json, analytic_catalogue()[3].json}, R"({"slices": 6})")));
  const std::string path = dir.path("damaged.brdfbake");
  detail::Pcg32 rng(2024);
  std::size_t rejected = 0, opened = 0;
  for (std::size_t k = 0; k < lib->size(); ++k) {
    const Material& m = lib->material(k);
    std::vector<std::uint8_t> filtered(m.section_data(), m.section_data() + m.section_size());
    fb::filter_section(flatbuffers::GetMutableRoot<fb::MaterialData>(filtered.data()), true);
    {  // undamaged, the section opens: the frame is written right
      ASSERT_NO_FATAL_FAILURE(write_compressed_section_file(path, m, filtered));
      Library t;
      std::string error;
      EXPECT_TRUE(t.open(path, &error)) << m.name() << ": " << error;
    }
    for (int round = 0; round < 150; ++round) {
      std::vector<std::uint8_t> damaged = filtered;
      for (int flips = 1 + int(rng.next_u32() % 4); flips > 0; --flips) damaged[rng.next_u32() % damaged.size()] ^= std::uint8_t(1 + rng.next_u32() % 255);
      ASSERT_NO_FATAL_FAILURE(write_compressed_section_file(path, m, damaged));
      Library t;
      std::string error;
      if (!t.open(path, &error)) {
        EXPECT_NE(error.find("damaged.brdfbake"), std::string::npos) << error;
        ++rejected;
        continue;
      }
      ++opened;
      const Material& d = t.material(0);
      for (double theta : {0.0, 40.0, 85.0}) {
        const BsdfSample s = d.sample(incident(theta, 20), 0.37f, 0.71f);
        if (s.ok()) {
          EXPECT_TRUE(std::isfinite(s.pdf) && s.pdf > 0 && std::isfinite(s.weight.r)) << m.name() << " round " << round;
        }
        BsdfSample batch[64];
        for (std::size_t i = 0, made = d.sample_batch(incident(theta, 20), round, batch, 64); i < made; ++i)
          if (batch[i].ok()) {
            EXPECT_TRUE(std::isfinite(batch[i].pdf) && std::isfinite(batch[i].weight.r));
          }
      }
    }
  }
  // Most damage is caught (a flipped bound no longer matches its slice's envelope, a flipped
  // link breaks the tree: 273 of the 300 here).
  EXPECT_GT(rejected, 200u);
  EXPECT_GT(opened, 0u);  // some damage is harmless to the structure, and those files must sample
}

// Leaves that pass the FlatBuffers verifier but not the runtime's own checks: a rectangle past
// the edge of [−1, 1]², a bound that no longer matches the slice's recorded envelope.
TEST(BadBakedFile, TamperedLeavesAreRejectedNamingMaterialSliceAndLeaf) {
  TempDir dir;
  Library lib;
  ASSERT_NO_FATAL_FAILURE(open_baked(dir, analytic_catalogue()[3].json, R"({"slices": 4})", &lib));
  const Material& m = lib.material(0);
  const std::vector<std::uint8_t> section(m.section_data(), m.section_data() + m.section_size());
  auto tampered = [&](auto&& change) {
    return tampered_open_error(dir, m, [&](fb::MaterialData* d) {
      auto* leaves = d->mutable_slices()->GetMutableObject(2)->mutable_leaves();
      change(leaves->GetMutableObject(leaves->size() / 2));
    });
  };
  // The repacked file itself is sound: what fails below fails for the change made.
  write_single_section_file(dir.path("repacked.brdfbake"), m, section);
  Library repacked;
  std::string error;
  ASSERT_TRUE(repacked.open(dir.path("repacked.brdfbake"), &error)) << error;

  const std::string rect = tampered([](fb::Leaf* l) { l->mutate_x0(65535), l->mutate_width(7); });
  EXPECT_NE(rect.find("has a rectangle outside"), std::string::npos) << rect;
  EXPECT_NE(rect.find("slice 2 leaf "), std::string::npos) << rect;
  EXPECT_NE(rect.find(std::string(m.name())), std::string::npos) << rect;
  const std::string bound = tampered([](fb::Leaf* l) { l->mutate_bound(2 * l->bound() + 1); });
  EXPECT_NE(bound.find("slice 2 has an envelope that does not match its leaves"), std::string::npos) << bound;
}

// A slice with more leaves than the alias table's 16-bit indices reach (the compiler's depth
// limit of 8 allows 4^8 = 65536) is rejected at open, naming the count, rather than sampled
// from a table whose indices wrapped. The same section with 65536 leaves gets past that check
// (and fails on its tree), so the limit is where it says.
TEST(BadBakedFile, ASliceWithMoreLeavesThanAnAliasTableIndexesIsRejected) {
  TempDir dir;
  Library lib;
  ASSERT_NO_FATAL_FAILURE(open_baked(dir, analytic_catalogue()[0].json, R"({"slices": 1})", &lib));
  const Material& m = lib.material(0);
  const auto* d = flatbuffers::GetRoot<fb::MaterialData>(m.section_data());
  auto open_error = [&](std::size_t leaf_count) {
    flatbuffers::FlatBufferBuilder b;
    const std::vector<fb::Node> nodes(1, fb::Node(fb::kLeafLinkBit));
    const std::vector<fb::Leaf> leaves(leaf_count, fb::Leaf(0, 0, 0, 0, 1.0f));
    const auto slice = fb::CreateSlice(b, 0.0f, 0.0f, 0.5, double(leaf_count) * 0x1p-30, b.CreateVectorOfStructs(nodes),
                                       b.CreateVectorOfStructs(leaves));
    const fb::BakeSettings& set = *d->settings();
    const auto settings = fb::CreateBakeSettings(b, 1, 1, set.phi_period(), set.max_depth(), set.n_max(),
                                                 set.image_resolution(), set.disk_map());
    const auto coefficients = b.CreateVector(d->coefficients()->data(), d->coefficients()->size());
    b.Finish(fb::CreateMaterialData(b, b.CreateString(d->name()->str()), d->model(), coefficients, 0, settings,
                                    b.CreateVector(&slice, 1)));
    const std::string path = dir.path("leaves.brdfbake");
    write_single_section_file(path, m, std::vector<std::uint8_t>(b.GetBufferPointer(), b.GetBufferPointer() + b.GetSize()));
    Library t;
    std::string error;
    EXPECT_FALSE(t.open(path, &error));
    return error;
  };
  const std::string over = open_error(65537);
  EXPECT_NE(over.find("slice 0 has 65537 leaves, more than a slice samples (65536)"), std::string::npos) << over;
  EXPECT_NE(over.find(std::string(m.name())), std::string::npos) << over;
  const std::string at = open_error(65536);
  EXPECT_EQ(at.find("more than a slice samples"), std::string::npos) << at;
}

// A half slice (fb::SliceHalf) whose tree or leaves break its layout: sampling would mirror
// leaves onto ones it already has (a dropped child that is a real node, a leaf across the axis)
// or leave a side without trials.
TEST(BadBakedFile, TamperedHalvesAreRejectedNamingTheSliceAndTheProblem) {
  TempDir dir;
  Library lib;
  ASSERT_NO_FATAL_FAILURE(open_baked(dir, analytic_catalogue()[3].json, R"({"slices": 4})", &lib));
  const Material& m = lib.material(0);
  const auto* data = flatbuffers::GetRoot<fb::MaterialData>(m.section_data());
  ASSERT_EQ(data->slices()->Get(2)->half(), fb::SliceHalf::lower);  // an isotropic material's slice
  const std::uint32_t root = data->slices()->Get(2)->nodes()->Get(0)->link();
  auto tampered = [&](auto&& change) {
    const std::string message = tampered_open_error(dir, m, [&](fb::MaterialData* d) { change(d->mutable_slices()->GetMutableObject(2)); });
    EXPECT_NE(message.find(std::string(m.name())), std::string::npos) << message;
    return message;
  };
  auto has = [](const std::string& message, const std::string& what) { return message.find(what) != std::string::npos; };
  const std::string dropped_is_leaf =
      tampered([&](fb::Slice* s) { s->mutable_nodes()->GetMutableObject(root + 2)->mutate_link(fb::kLeafLinkBit); });
  EXPECT_TRUE(has(dropped_is_leaf, "slice 2 node " + std::to_string(root + 2) + " should link the mirror")) << dropped_is_leaf;
  const std::string kept_is_mirror =
      tampered([&](fb::Slice* s) { s->mutable_nodes()->GetMutableObject(root)->mutate_link(fb::kMirrorLink); });
  EXPECT_TRUE(has(kept_is_mirror, "slice 2 node " + std::to_string(root) + " links a mirror out of place")) << kept_is_mirror;
  const std::string across = tampered([](fb::Slice* s) {
    fb::Leaf* l = s->mutable_leaves()->GetMutableObject(0);
    l->mutate_y0(static_cast<std::uint16_t>(fb::kGridMidline - l->height()));
  });
  EXPECT_TRUE(has(across, "slice 2 leaf 0 crosses the axis of its half")) << across;
  const std::string unknown = tampered([](fb::Slice* s) { ASSERT_TRUE(s->mutate_half(static_cast<fb::SliceHalf>(3))); });
  EXPECT_TRUE(has(unknown, "slice 2 has an unknown half")) << unknown;
  const std::string whole = tampered([](fb::Slice* s) { ASSERT_TRUE(s->mutate_half(fb::SliceHalf::whole)); });
  EXPECT_TRUE(has(whole, "slice 2 node " + std::to_string(root + 2) + " links a mirror out of place")) << whole;
}

// A slice integral far below its envelope (a damaged file: mean trials 10^300 as recorded) opens,
// as an extreme but well-formed bake would, and every sampling entry then ends with a reported
// failure (the pdf f cos / I is beyond float range): the batch no longer plans the 10^300
// stratified trials its pass would take, which never ended.
TEST(BadBakedFile, AnIntegralFarBelowItsEnvelopeEndsEverySamplingCall) {
  TempDir dir;
  Library lib;
  ASSERT_NO_FATAL_FAILURE(open_baked(dir, analytic_catalogue()[3].json, R"({"slices": 4})", &lib));
  const Material& m = lib.material(0);
  write_tampered_copy(dir.path("tiny.brdfbake"), m, [](fb::MaterialData* d) {
    for (flatbuffers::uoffset_t i = 0; i < d->slices()->size(); ++i) ASSERT_TRUE(d->mutable_slices()->GetMutableObject(i)->mutate_integral(1e-300));
  });
  Library t;
  std::string error;
  ASSERT_TRUE(t.open(dir.path("tiny.brdfbake"), &error)) << error;
  const Material& tiny = t.material(0);
  std::vector<BsdfSample> out(256);
  ASSERT_EQ(tiny.sample_batch(incident(40), 7, out.data(), out.size()), out.size());
  for (const BsdfSample& s : out) EXPECT_EQ(s.status, SampleStatus::out_of_range);
  EXPECT_EQ(tiny.sample(incident(40), 0.3f, 0.6f).status, SampleStatus::out_of_range);
}

// Settings the FlatBuffers verifier accepts but sampling could not use: an azimuthal period of
// zero, tiny (the azimuth's reduction by it must stay in range), or beyond a full turn.
TEST(BadBakedFile, AnAzimuthalPeriodOutOfRangeIsRejected) {
  TempDir dir;
  const CatalogueEntry* aniso = nullptr;
  for (const CatalogueEntry& c : analytic_catalogue())
    if (c.anisotropic && !c.expensive && aniso == nullptr) aniso = &c;
  ASSERT_NE(aniso, nullptr);
  Library lib;
  ASSERT_NO_FATAL_FAILURE(open_baked(dir, aniso->json, R"({"slices": 3, "phi_slices": 3})", &lib));
  const Material& m = lib.material(0);
  for (const float period : {0.0f, 1e-30f, 7.0f}) {
    write_tampered_copy(dir.path("period.brdfbake"), m,
                        [&](fb::MaterialData* d) { ASSERT_TRUE(d->mutable_settings()->mutate_phi_period(period)); });
    Library t;
    std::string error;
    EXPECT_FALSE(t.open(dir.path("period.brdfbake"), &error)) << period;
    EXPECT_NE(error.find("azimuthal period"), std::string::npos) << period << ": " << error;
  }
}

// A coefficient the verifier cannot judge (Lambert's albedo 1e40: f beyond float range) must
// not come back as an Inf sample: sample reports out_of_range instead.
TEST(BadBakedFile, AParameterBeyondFloatRangeGivesAReportedFailureNotInf) {
  TempDir dir;
  Library lib;
  ASSERT_NO_FATAL_FAILURE(open_baked(dir, analytic_catalogue()[0].json, R"({"slices": 3})", &lib));
  const Material& m = lib.material(0);
  ASSERT_EQ(m.model(), ModelId::lambert);
  write_tampered_copy(dir.path("huge.brdfbake"), m, [](fb::MaterialData* d) { d->mutable_coefficients()->Mutate(0, 1e40); });
  Library t;
  std::string error;
  ASSERT_TRUE(t.open(dir.path("huge.brdfbake"), &error)) << error;
  for (const float u : {0.1f, 0.5f, 0.9f}) {
    const BsdfSample s = t.material(0).sample(incident(35), u, 0.4f);
    EXPECT_EQ(s.status, SampleStatus::out_of_range) << u;
  }
}

TEST(BadBake, ABakeThatFailsLeavesNoOutputFile) {
  TempDir dir;
  const std::string out = dir.path("out.brdfbake");
  compiler::MaterialSpec spec;
  spec.name = "broken";
  spec.model = ModelId::blinn;
  spec.coefficients = {NAN, 0.5, 10.0};  // kd NaN: f is NaN everywhere
  spec.label = "test: 'broken'";
  spec.settings.theta_slices = 4;
  EXPECT_THROW(compiler::bake_library({spec}, out, {}), compiler::InputError);
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& e : std::filesystem::directory_iterator(dir.path("")))
    EXPECT_EQ(e.path().string().find("out.brdfbake"), std::string::npos) << "left behind: " << e.path();
}

}  // namespace
}  // namespace brdfbake::test

namespace brdfbake::test {
namespace {

// f evaluated to something no sampler can use: the bake stops with the material and the
// direction. The models reject such values through their parameter ranges, so the
// coefficients are built here by hand, below those checks.
std::string bake_slice_error(ModelId id, const std::vector<double>& coefficients) {
  BrdfModel brdf;
  EXPECT_TRUE(BrdfModel::from_coefficients(id, coefficients.data(), coefficients.size(), nullptr, &brdf));
  compiler::BakeSettings settings;
  try {
    compiler::build_slice(brdf, 0.3f, 0.0f, DiskMap::equal_area, settings, 1, "lib.json: materials[0] 'broken' slice 7");
  } catch (const compiler::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(BadModelValue, NegativeOrInfiniteValuesFailTheBakeNamingTheMaterialAndTheDirection) {
  const std::string negative = bake_slice_error(ModelId::lambert, {-0.5});
  EXPECT_NE(negative.find("'broken' slice 7"), std::string::npos) << negative;
  EXPECT_NE(negative.find("negative"), std::string::npos) << negative;
  EXPECT_NE(negative.find("wi = ("), std::string::npos) << negative;
  // Two lobes of 1e308 each overflow to +inf wherever the lobes are positive.
  const std::string infinite = bake_slice_error(ModelId::lafortune, {0, 2, 1, 1, 1, 0, 1e308, 1, 1, 1, 0, 1e308});
  EXPECT_NE(infinite.find("infinite"), std::string::npos) << infinite;
  EXPECT_NE(infinite.find("wo = ("), std::string::npos) << infinite;
}

}  // namespace
}  // namespace brdfbake::test
