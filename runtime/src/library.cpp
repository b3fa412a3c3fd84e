// Library: map the baked file, verify it once, inflate compressed sections, index materials;
// load each measured table once, for every material that samples it.
//
// Untrusted input is the normal case: the FlatBuffers verifier checks every offset of the
// directory and of each section, open() that every section lies in the file's section area,
// then verify_material() checks what the verifier cannot know
// (enum ranges, tree links, leaf rectangles, finite bounds, envelopes against the leaves, sizes
// against the settings), so the sampling code can read without checks.
#include <zstd.h>
#if defined(__GLIBC__)
#include <malloc.h>  // malloc_trim
#endif

#include <algorithm>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <mutex>
#include <new>
#include <string>
#include <utility>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/checksums.h"
#include "brdfbake/file_layout.h"
#include "brdfbake/runtime.h"
#include "brdfbake/leaf_rect.h"
#include "brdfbake/section_filter.h"
#include "brdfbake/slice_half.h"
#include "brdfbake/slice_incident.h"
#include "mapped_file.h"
#include "measured_table.h"
#include "material_state.h"

namespace brdfbake {

// ModelId (model_id.h) and the schema's Model enum must name every model alike, so that a
// model added to one and not the other does not build rather than misnumber files.
#define BRDFBAKE_SAME_MODEL_ID(name) static_assert(int(ModelId::name) == int(fb::Model::name), #name);
BRDFBAKE_SAME_MODEL_ID(lambert) BRDFBAKE_SAME_MODEL_ID(lewis) BRDFBAKE_SAME_MODEL_ID(blinn)
BRDFBAKE_SAME_MODEL_ID(ward) BRDFBAKE_SAME_MODEL_ID(cook_torrance) BRDFBAKE_SAME_MODEL_ID(merl)
BRDFBAKE_SAME_MODEL_ID(ashikhmin_shirley) BRDFBAKE_SAME_MODEL_ID(beard_maxwell) BRDFBAKE_SAME_MODEL_ID(coupled)
BRDFBAKE_SAME_MODEL_ID(htsg) BRDFBAKE_SAME_MODEL_ID(lafortune) BRDFBAKE_SAME_MODEL_ID(minnaert)
BRDFBAKE_SAME_MODEL_ID(oren_nayar) BRDFBAKE_SAME_MODEL_ID(phong) BRDFBAKE_SAME_MODEL_ID(poulin_fournier)
BRDFBAKE_SAME_MODEL_ID(schlick_single) BRDFBAKE_SAME_MODEL_ID(schlick_double) BRDFBAKE_SAME_MODEL_ID(strauss)
#undef BRDFBAKE_SAME_MODEL_ID
static_assert(int(fb::Model::MAX) + 1 == kModelCount, "ModelId and fb::Model hold different counts of models");

// One slot per measured table the file holds, loaded with the first material that names it.
struct TableSlot {
  const fb::MeasuredTable* entry = nullptr;
  const std::uint8_t* stored = nullptr;  // its section as stored, in the mapped file
  std::once_flag once;
  std::unique_ptr<std::uint64_t[]> inflated;  // a zstd table's values
  models::Merl table;                         // set once loaded
  std::string error;                          // why loading failed ("" if it did not)
};

// One slot per material the Library lists, in name order. A slot is loaded (checksum, inflate,
// verify, tables) once: at open, or with OpenOptions::lazy at its first lookup, under its
// once_flag; after that it is only read.
struct Library::Slot {
  const fb::MaterialEntry* entry = nullptr;
  TableSlot* table = nullptr;                          // the measured table it samples, if any
  const std::uint8_t* stored = nullptr;                // its section as stored, in the mapped file
  std::string label;                                   // "material i 'name'"
  std::once_flag once;
  std::unique_ptr<std::uint64_t[]> inflated;           // a zstd section, where SliceSampler::one_evaluation keeps it
  std::unique_ptr<Material::State> state;              // null until loaded, or if loading failed
  std::string error;                                   // why loading failed ("" if it did not)
};

struct Library::Impl {
  std::string path;
  detail::MappedFile file;
  bool lazy = false;
  SliceChoice slice_choice = SliceChoice::nearest;
  SliceSampler sampler = SliceSampler::rejection;
  std::size_t count = 0;
  std::unique_ptr<Slot[]> slots;
  std::unique_ptr<TableSlot[]> tables;  // one for each of Library.tables
  std::vector<Material> materials;  // materials[i] serves slots[i] once it is loaded
};

namespace {

constexpr std::uint64_t kMaxSectionBytes = std::uint64_t(1) << 32;  // 4 GiB: refuse anything larger
using fb::kLeafLinkBit;

bool finite_nonnegative(double v) { return std::isfinite(v) && v >= 0; }

// Checks one slice's tree; returns an empty string or the problem.
std::string verify_slice(const fb::Slice& s) {
  const auto* nodes = s.nodes();
  const auto* leaves = s.leaves();
  if (nodes == nullptr || nodes->size() == 0) return "has no quadtree nodes";
  if (leaves == nullptr || leaves->size() == 0) return "has no leaves";
  if (leaves->size() > detail::kMaxAliasIndices)
    return "has " + std::to_string(leaves->size()) + " leaves, more than a slice samples (" + std::to_string(detail::kMaxAliasIndices) + ")";
  const fb::SliceHalf half = s.half();
  if (half > fb::SliceHalf::MAX) return "has an unknown half";
  if (!std::isfinite(s.theta()) || s.theta() < 0 || s.theta() >= 1.5707964f) return "has an incident elevation out of [0, 90°)";
  if (!std::isfinite(s.phi())) return "has a non-finite azimuth";
  if (!finite_nonnegative(s.integral()) || !finite_nonnegative(s.envelope())) return "has a non-finite or negative integral";
  if (s.integral() > 0 && !(s.envelope() >= s.integral() * 0.999)) return "has an envelope below its integral";
  std::vector<std::uint8_t> leaf_seen(leaves->size(), 0);
  // A half's tree: the root is split and exactly its two children on the dropped side link the
  // mirror.
  const std::uint32_t root = nodes->Get(0)->link();
  if (half != fb::SliceHalf::whole && ((root & kLeafLinkBit) || std::uint64_t(root) + 4 > nodes->size()))
    return "is a half without a split root";
  for (flatbuffers::uoffset_t i = 0; i < nodes->size(); ++i) {
    const std::uint32_t link = nodes->Get(i)->link();
    const bool dropped = half != fb::SliceHalf::whole && i >= root && i < root + 4 && fb::drops_root_child(half, int(i - root));
    if (dropped != (link == fb::kMirrorLink)) return "node " + std::to_string(i) + (dropped ? " should link the mirror" : " links a mirror out of place");
    if (dropped) continue;
    if (link & kLeafLinkBit) {
      const std::uint32_t leaf = link & ~kLeafLinkBit;
      if (leaf >= leaves->size()) return "node " + std::to_string(i) + " names a leaf out of range";
      if (leaf_seen[leaf]++) return "leaf " + std::to_string(leaf) + " is reached twice";
    } else if (link <= i || std::uint64_t(link) + 4 > nodes->size()) {
      return "node " + std::to_string(i) + " has a child link out of range";
    }
  }
  for (flatbuffers::uoffset_t i = 0; i < leaves->size(); ++i) {
    const fb::Leaf& l = *leaves->Get(i);
    if (!fb::leaf_rect_valid(l)) return "leaf " + std::to_string(i) + " has a rectangle outside [-1, 1]²";
    if (!fb::leaf_on_kept_side(half, l)) return "leaf " + std::to_string(i) + " crosses the axis of its half";
    if (!finite_nonnegative(l.bound())) return "leaf " + std::to_string(i) + " has a non-finite or negative bound";
    if (!leaf_seen[i]) return "leaf " + std::to_string(i) + " is not in the tree";
  }
  return {};
}

// The float at or above x ≥ 0 (a bound may round up, never down): where the conversion rounded
// down, the next float up, one step of its bits (std::nextafter was a quarter of the open's
// table building).
float float_at_least(double x) {
  float f = static_cast<float>(x);
  if (double(f) < x) {
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    ++bits;
    std::memcpy(&f, &bits, sizeof f);
  }
  return f;
}

// The leaves' indices heaviest first, by classes of volume: class c holds the volumes whose
// binary exponent is c below the largest one's (the last class the rest), each class in file
// order, and the zero volumes after them all. A counting sort: linear, deterministic, and for
// the cache as good as a full sort, which made opening a brushed Ward–Dür 2.5× slower.
void order_by_volume(const std::vector<double>& volume, std::vector<std::uint32_t>* order) {
  constexpr int kClasses = 32;
  auto exponent = [](double v) {  // of a finite v ≥ 0 (verified): 0 for zero and subnormals
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    return static_cast<int>(bits >> 52);
  };
  int top = 0;
  for (double v : volume) top = std::max(top, exponent(v));
  auto class_of = [&](double v) {
    if (!(v > 0)) return kClasses;  // zero volumes last, after every class
    return exponent(v) == 0 ? kClasses - 1 : std::min(top - exponent(v), kClasses - 1);
  };
  std::uint32_t start[kClasses + 2] = {};
  for (double v : volume) ++start[class_of(v) + 1];
  for (int c = 0; c <= kClasses; ++c) start[c + 1] += start[c];
  order->resize(volume.size());
  for (std::uint32_t k = 0; k < volume.size(); ++k) (*order)[start[class_of(volume[k])]++] = k;
}

// The share of a leaf's rectangle inside the unit disk.
double disk_share(const fb::Leaf& l) {
  const double x0 = fb::leaf_x0(l), y0 = fb::leaf_y0(l);
  return rect_disk_share(x0, y0, x0 + fb::leaf_width(l), y0 + fb::leaf_height(l));
}

// Slice i's densities for SliceSampler::one_evaluation, from the parts its alias table gives
// the leaves (in sampling order, leaf j = stored leaf order[j]): a draw picks leaf j with
// P_j = parts_j / (n · 65536), then a point uniform in its rectangle, mirrored on a coin in a
// half slice, again while it falls off the disk. The density on the disk in leaf j is then
// P_j / (area_j · (1 + folds) · P_in), with P_in = Σ P_j · (share of rectangle j in the disk).
void build_one_evaluation(Material::State* st, std::size_t i, const std::vector<std::uint32_t>& order,
                          const std::vector<std::uint64_t>& parts, std::size_t* at) {
  const detail::SliceState& ss = st->slices[i];
  const fb::Slice* s = st->data->slices()->Get(static_cast<flatbuffers::uoffset_t>(i));
  detail::OneEvaluationSlice& oe = st->one_evaluation_slices[i];
  oe.nodes = reinterpret_cast<const fb::Node*>(s->nodes()->Data());
  oe.stored_leaves = reinterpret_cast<const fb::Leaf*>(s->leaves()->Data());
  oe.half = s->half();
  const std::uint32_t stored_count = s->leaves()->size();
  float* sampled = &st->leaf_densities[*at];
  float* stored = sampled + ss.leaf_count;
  *at += ss.leaf_count + stored_count;
  const double whole = double(ss.leaf_count) * detail::kSlotParts;
  double in_disk = 0;
  for (std::uint32_t j = 0; j < ss.leaf_count; ++j) in_disk += double(parts[j]) / whole * disk_share(oe.stored_leaves[order[j]]);
  std::fill(stored, stored + stored_count, 0.0f);
  for (std::uint32_t j = 0; j < ss.leaf_count; ++j) {
    const double area = fb::leaf_area(oe.stored_leaves[order[j]]) * (1 + ss.fold_x + ss.fold_y);
    sampled[j] = in_disk > 0 ? static_cast<float>(double(parts[j]) / whole / (area * in_disk)) : 0.0f;
    stored[order[j]] = sampled[j];
  }
  oe.sampled_density = sampled;
  oe.stored_density = stored;
}

// Every slice's leaves as sampling picks them, and their alias table. The leaves are ordered by
// volume, largest first: picks ∝ volume then mostly read a few cache lines at the front (in a
// brushed Ward–Dür, 16 % of the leaves take 90 % of the picks). The table gives leaf i exactly
// parts_i / (n · 65536); bound_i becomes parts_i · c / area_i, with c the least factor at which
// no bound falls below the stored one, so that pick probability and area · bound stay in one
// ratio (up to rounding the bound up to a float) and the samples stay exactly ∝ g. That raises
// the mean trials by at most 1/65535. These leaves are all sampling reads, the batch's
// stratified pass included; the file's leaves stay as they are, for SliceSampler::
// one_evaluation's pdf and for section_data().
std::string build_alias_tables(Material::State* st) {
  auto stored_leaves = [st](std::size_t i) { return st->data->slices()->Get(static_cast<flatbuffers::uoffset_t>(i))->leaves(); };
  // Leaves without volume (the slivers standing for squares off the disk: 14 % of a brushed
  // Ward–Dür's) are never picked, so sampling leaves them out, and its slots with them.
  std::size_t total = 0, stored_total = 0;
  for (std::size_t i = 0; i < st->slices.size(); ++i) {
    std::uint32_t with_volume = 0;
    for (const fb::Leaf* l : *stored_leaves(i)) with_volume += l->bound() > 0;
    st->slices[i].leaf_count = with_volume > 0 ? with_volume : stored_leaves(i)->size();
    total += st->slices[i].leaf_count, stored_total += stored_leaves(i)->size();
  }
  st->alias.resize(total);
  st->sampled_leaves.resize(total);
  if (st->one_evaluation) st->one_evaluation_slices.resize(st->slices.size()), st->leaf_densities.resize(total + stored_total);
  std::size_t density_at = 0;
  std::vector<double> volume, sorted;
  std::vector<std::uint32_t> order;
  std::vector<std::uint64_t> parts;
  detail::AliasTableBuilder builder;
  std::size_t at = 0;
  for (std::size_t i = 0; i < st->slices.size(); ++i) {
    detail::SliceState& ss = st->slices[i];
    const fb::Leaf* stored = reinterpret_cast<const fb::Leaf*>(stored_leaves(i)->Data());
    volume.resize(stored_leaves(i)->size());
    double sum = 0;
    for (std::size_t k = 0; k < volume.size(); ++k) sum += volume[k] = fb::leaf_volume(stored[k]);
    const double envelope = st->data->slices()->Get(static_cast<flatbuffers::uoffset_t>(i))->envelope();
    if (!(std::fabs(sum * (1 + ss.fold_x + ss.fold_y) - envelope) <= 1e-9 * envelope))
      return "slice " + std::to_string(i) + " has an envelope that does not match its leaves";
    order_by_volume(volume, &order);
    const std::uint32_t n = ss.leaf_count;  // the first n of `order`: the leaves with volume
    sorted.resize(n);
    for (std::uint32_t k = 0; k < n; ++k) sorted[k] = volume[order[k]];
    parts.resize(n);
    detail::quantize_weights(sorted.data(), n, parts.data());
    double c = 0;
    for (std::uint32_t k = 0; k < n; ++k)
      if (parts[k] > 0) c = std::max(c, sorted[k] / double(parts[k]));
    fb::Leaf* out = &st->sampled_leaves[at];
    ss.kept_envelope = 0;
    for (std::uint32_t k = 0; k < n; ++k) {
      const fb::Leaf& leaf = stored[order[k]];
      const float bound = parts[k] > 0 ? float_at_least(double(parts[k]) * c / fb::leaf_area(leaf)) : 0.0f;
      if (!std::isfinite(bound)) return "slice " + std::to_string(i) + " leaf " + std::to_string(order[k]) + " has a bound too large to sample";
      out[k] = fb::Leaf(leaf.x0(), leaf.y0(), leaf.width(), leaf.height(), bound);
      ss.kept_envelope += fb::leaf_volume(out[k]);
    }
    builder.build(parts.data(), n, &st->alias[at]);
    if (st->one_evaluation) build_one_evaluation(st, i, order, parts, &density_at);
    ss.leaves = out;
    ss.alias = &st->alias[at];
    at += n;
  }
  return {};
}

// Checks a material's data, with `measured` its table (none unless merl), and fills *st.
std::string verify_material(const fb::MaterialData& d, const models::Merl& measured, Material::State* st) {
  if (d.name() == nullptr) return "section has no name";
  if (d.model() > fb::Model::MAX) return "unknown model id " + std::to_string(int(d.model()));
  const fb::BakeSettings* set = d.settings();
  if (set == nullptr) return "has no bake settings";
  const int nt = set->theta_slices(), np = set->phi_slices();
  if (set->disk_map() > fb::DiskMap::MAX) return "has an unknown disk map";
  if (nt < 1 || np < 1) return "has a slice count of zero";
  // (A lower limit keeps the hot path's reduction of an azimuth by the period within int range.)
  if (!(set->phi_period() >= 1e-6f) || !(set->phi_period() <= 6.2832f)) return "has an azimuthal period outside [1e-6, 2π]";
  if (!std::isfinite(set->phi_origin())) return "has a non-finite symmetry axis";
  if (d.slices() == nullptr || d.slices()->size() != std::size_t(nt) * np) return "has a slice count that does not match its settings";
  if ((d.model() == fb::Model::merl) != (measured.rgb != nullptr || measured.rgb_half != nullptr))
    return d.model() == fb::Model::merl ? "merl material without a measured table" : "names a measured table but is not merl";
  if (d.coefficients() != nullptr) st->coefficients.assign(d.coefficients()->begin(), d.coefficients()->end());
  if (!BrdfModel::from_coefficients(static_cast<ModelId>(d.model()), st->coefficients.data(), st->coefficients.size(), measured,
                                    &st->brdf))
    return "has coefficients that do not fit its model";
  st->name = d.name()->str();
  st->theta_slices = nt;
  st->phi_slices = np;
  st->slices_per_radian = nt / (kPi / 2);
  st->nearest_theta.build(nt);
  st->phi_period = set->phi_period();
  st->phi_mirror = set->phi_mirror();
  st->phi_origin = std::fmod(set->phi_origin(), st->phi_period);
  st->phi_step = st->phi_mirror ? (np > 1 ? st->phi_period / 2 / (np - 1) : 0.0) : st->phi_period / np;
  st->inv_phi_period = 1 / st->phi_period;
  st->inv_phi_step = st->phi_step > 0 ? 1 / st->phi_step : 0.0;
  st->half_turn_mirror = st->phi_mirror && np >= 2 && std::fabs(st->phi_period - kPi) < 1e-6;
  if (st->half_turn_mirror) st->nearest_phi.build(set->phi_origin(), np);
  st->data = &d;
  st->slices.resize(d.slices()->size());
  st->infos.reserve(d.slices()->size());
  for (flatbuffers::uoffset_t i = 0; i < d.slices()->size(); ++i) {
    const fb::Slice* s = d.slices()->Get(i);
    if (s == nullptr) return "slice " + std::to_string(i) + " is missing";
    const std::string problem = verify_slice(*s);
    if (!problem.empty()) return "slice " + std::to_string(i) + " " + problem;
    detail::SliceState& ss = st->slices[i];
    const fb::SliceIncident incident = fb::slice_incident(s->theta(), s->phi());
    ss.cos_phi = incident.cos_phi;
    ss.sin_phi = incident.sin_phi;
    ss.wo = incident.wo;
    ss.integral = s->integral();
    ss.inv_integral = s->integral() > 0 ? 1.0 / s->integral() : 0.0;
    st->infos.push_back({s->theta(), s->phi(), s->integral(), s->envelope(), s->nodes()->size(), s->leaves()->size()});
    ss.map = static_cast<DiskMap>(set->disk_map());
    ss.fold_x = s->half() == fb::SliceHalf::left ? 1.0 : 0.0;
    ss.fold_y = s->half() == fb::SliceHalf::lower ? 1.0 : 0.0;
  }
  if (st->brdf.has_incident()) {  // filled before any pointer into it is taken
    st->incidents.reserve(st->slices.size());
    for (const detail::SliceState& ss : st->slices) st->incidents.push_back(st->brdf.incident(ss.wo));
    for (std::size_t i = 0; i < st->slices.size(); ++i) st->slices[i].incident = &st->incidents[i];
  }
  return build_alias_tables(st);
}

// Returns the heap's free memory to the system (glibc), so that what opening a material freed
// (a measured table's restore scratch is as large as the table) does not stay resident: glibc
// keeps freed blocks below its raised mmap threshold in the heap (docs/performance.md).
// A lazy load trims after sections this large (a measured table's, an anisotropic material's);
// an eager open trims once, at its end.
constexpr std::uint64_t kTrimAfterBytes = 1u << 20;
void release_free_heap() noexcept {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

// Loads a measured table once (its slot's once_flag); returns its problem, or "".
std::string load_table(TableSlot* t, const detail::MappedFile& file) {
  std::call_once(t->once, [&] {
    t->error = detail::load_measured_table(*t->entry, t->stored, file, &t->inflated, &t->table);
    if (t->entry->raw_size() >= kTrimAfterBytes) release_free_heap();
  });
  return t->error;
}

// Material e's section from its stored bytes: the checksum, then inflate (into *owned) and
// restore for a zstd section, the FlatBuffers verifier on what the runtime reads. Returns "" with
// *section and *size set, or the problem.
std::string read_section(const fb::MaterialEntry& e, const std::uint8_t* stored, const detail::MappedFile& file,
                         std::unique_ptr<std::uint64_t[]>* owned, const std::uint8_t** section, std::size_t* size) {
  std::size_t stored_size = static_cast<std::size_t>(e.section_size());  // within the mapped file: checked at open
  if (fb::section_checksum(stored, stored_size) != e.section_checksum()) return "section checksum mismatch: the section is damaged";
  if (e.raw_size() > kMaxSectionBytes) return "section size out of range";
  *section = stored, *size = stored_size;
  if (e.compression() == fb::Compression::zstd) {
    const unsigned long long frame = ZSTD_getFrameContentSize(stored, stored_size);
    if (frame == ZSTD_CONTENTSIZE_ERROR || frame == ZSTD_CONTENTSIZE_UNKNOWN || frame != e.raw_size())
      return "compressed section does not declare the promised size";
    auto buffer = std::unique_ptr<std::uint64_t[]>(new std::uint64_t[(frame + 7) / 8]);
    const std::size_t got = ZSTD_decompress(buffer.get(), frame, stored, stored_size);
    if (ZSTD_isError(got) || got != frame) return "compressed section is corrupt";
    file.release(stored, stored_size);  // read once: its pages need not stay resident
    *section = reinterpret_cast<const std::uint8_t*>(buffer.get());
    *size = static_cast<std::size_t>(frame);
    *owned = std::move(buffer);
  } else if (e.compression() != fb::Compression::none) {
    return "unknown compression";
  } else if (stored_size != e.raw_size()) {
    return "section size does not match the directory";
  }
  if (reinterpret_cast<std::uintptr_t>(*section) % 8 != 0) return "section is misaligned";
  flatbuffers::Verifier inner(*section, *size);
  if (!inner.VerifyBuffer<fb::MaterialData>(nullptr)) return "section fails FlatBuffers verification";
  if (*owned) {  // the inflated copy's quadtrees are still filtered
    fb::filter_section(flatbuffers::GetMutableRoot<fb::MaterialData>(owned->get()), false);
    flatbuffers::Verifier restored(*section, *size);
    if (!restored.VerifyBuffer<fb::MaterialData>(nullptr)) return "section fails FlatBuffers verification once its quadtrees are restored";
  }
  return {};
}

// Loads one material: its measured table, its section, checked, then its tables. Rejection
// sampling reads only those tables after, so an inflated section is let go (section_data()
// inflates it again if asked) and a raw one's pages are; SliceSampler::one_evaluation keeps the
// section for pdf(). Returns the problem, or "" with slot->state set.
std::string load_slot(Library::Slot* slot, const detail::MappedFile& file, SliceChoice choice, SliceSampler sampler) {
  const fb::MaterialEntry* e = slot->entry;
  models::Merl measured;
  if (slot->table != nullptr) {
    const std::string problem = load_table(slot->table, file);
    if (!problem.empty()) return "measured table " + std::to_string(e->measured_table()) + ": " + problem;
    measured = slot->table->table;
  }
  std::unique_ptr<std::uint64_t[]> owned;
  const std::uint8_t* section = nullptr;
  std::size_t section_size = 0;
  std::string problem = read_section(*e, slot->stored, file, &owned, &section, &section_size);
  if (!problem.empty()) return problem;
  auto st = std::make_unique<Material::State>();
  st->blend_slices = choice == SliceChoice::blend;
  st->one_evaluation = sampler == SliceSampler::one_evaluation;
  const fb::MaterialData* md = flatbuffers::GetRoot<fb::MaterialData>(section);
  problem = verify_material(*md, measured, st.get());
  if (!problem.empty()) return problem;
  if (st->name != e->name()->str()) return "section names another material";
  if (static_cast<int>(md->model()) != static_cast<int>(e->model())) return "section has another model than the directory";
  st->content_hash = e->content_hash();
  st->entry = e;
  st->stored = slot->stored;
  st->file = &file;
  st->section_size = section_size;
  if (!st->one_evaluation && owned) {
    st->data = nullptr;  // let go with `owned`
  } else {
    st->section = section;
    if (!st->one_evaluation) file.release(section, section_size);
    slot->inflated = std::move(owned);
  }
  slot->state = std::move(st);
  return "";
}

std::string entry_label(flatbuffers::uoffset_t i, const fb::MaterialEntry* e) {
  return "material " + std::to_string(i) + (e->name() ? " '" + e->name()->str() + "'" : std::string());
}

// Whether the directory's values are those its checksum was made of (entries without a name
// are left to the check that names them).
bool directory_intact(const fb::Library& lib) {
  auto view = [](const flatbuffers::String* s) { return s ? std::string_view(s->c_str(), s->size()) : std::string_view(); };
  fb::DirectoryChecksum sum(lib.format_version(), view(lib.generator()), lib.sections_size());
  for (const fb::MaterialEntry* e : *lib.materials()) {
    if (e->name() == nullptr) return true;
    sum.add_entry(view(e->name()), e->model(), e->content_hash(), e->compression(), e->raw_size(), e->section_offset(),
                  e->section_size(), e->section_checksum(), e->bake_key(), e->measured_table());
  }
  if (lib.tables() != nullptr)
    for (const fb::MeasuredTable* t : *lib.tables())
      sum.add_table(t->digest(), t->half(), t->compression(), t->raw_size(), t->section_offset(), t->section_size(), t->section_checksum());
  return sum.digest() == lib.directory_checksum();
}

// Whether a section of `size` bytes at `offset` lies in a section area of `area_size` bytes,
// at an aligned offset.
bool section_in_area(std::uint64_t offset, std::uint64_t size, std::uint64_t area_size) {
  return offset % fb::kSectionAlignment == 0 && offset <= area_size && size <= area_size - offset;
}

// Checks the directory's measured tables and fills one slot for each; returns "" or the problem.
std::string index_tables(const fb::Library& lib, const std::uint8_t* area, std::unique_ptr<TableSlot[]>* slots) {
  const std::size_t n = lib.tables() ? lib.tables()->size() : 0;
  *slots = std::make_unique<TableSlot[]>(n);
  for (flatbuffers::uoffset_t k = 0; k < n; ++k) {
    const fb::MeasuredTable* t = lib.tables()->Get(k);
    if (!section_in_area(t->section_offset(), t->section_size(), lib.sections_size()))
      return "measured table " + std::to_string(k) + ": section out of the file's bounds or misaligned";
    (*slots)[k].entry = t;
    (*slots)[k].stored = area + t->section_offset();
  }
  return {};
}

}  // namespace

const std::uint8_t* detail::reload_section(const Material::State& st) noexcept {
  try {
    std::call_once(st.reload_once, [&] {
      std::unique_ptr<std::uint64_t[]> owned;
      const std::uint8_t* section = nullptr;
      std::size_t size = 0;
      if (read_section(*st.entry, st.stored, *st.file, &owned, &section, &size).empty()) st.reloaded = std::move(owned);
    });
  } catch (...) {
    return nullptr;  // out of memory: call_once lets a later call try again
  }
  return reinterpret_cast<const std::uint8_t*>(st.reloaded.get());
}

Library::Library() noexcept = default;
Library::~Library() = default;
Library::Library(Library&&) noexcept = default;
Library& Library::operator=(Library&&) noexcept = default;

void Library::close() noexcept { impl_.reset(); }

bool Library::open(const std::string& path, std::string* error, const OpenOptions& options) noexcept {
  close();
  std::string problem;
  try {
    auto impl = std::make_unique<Impl>();
    impl->path = path;
    auto fail = [&](const std::string& what) {
      *error = path + ": " + what;
      return false;
    };
    if (!impl->file.open(path, &problem)) return fail("cannot open: " + problem);
    const std::uint8_t* data = impl->file.data();
    const std::size_t size = impl->file.size();
    if (size < 12 || !flatbuffers::BufferHasIdentifier(data, fb::LibraryIdentifier(), true))
      return fail("not a brdfbake file (missing the BRDB identifier)");
    const std::uint64_t directory_size = std::uint64_t(flatbuffers::GetPrefixedSize(data)) + sizeof(flatbuffers::uoffset_t);
    if (directory_size > size)
      return fail("truncated file: " + std::to_string(size) + " bytes, its directory alone takes " + std::to_string(directory_size));
    flatbuffers::Verifier outer(data, static_cast<std::size_t>(directory_size));
    if (!fb::VerifySizePrefixedLibraryBuffer(outer)) return fail("corrupt file (FlatBuffers verification failed)");
    const fb::Library* lib = fb::GetSizePrefixedLibrary(data);
    if (lib->format_version() != kFormatVersion)
      return fail("format version " + std::to_string(lib->format_version()) + ", this runtime reads version " +
                  std::to_string(kFormatVersion));
    const std::uint64_t area_start = fb::section_area_start(directory_size);
    if (area_start > size || lib->sections_size() != size - area_start)
      return fail("truncated or padded file: " + std::to_string(size) + " bytes, its directory promises " +
                  std::to_string(area_start) + " + " + std::to_string(lib->sections_size()));
    if (lib->materials() == nullptr) return fail("has no material directory");
    const auto& entries = *lib->materials();
    if (!directory_intact(*lib)) return fail("directory checksum mismatch: the file is damaged");
    std::vector<std::string> wanted = options.materials;  // sorted, to look each entry up
    std::sort(wanted.begin(), wanted.end());
    wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
    std::vector<bool> wanted_found(wanted.size(), false);
    std::vector<std::pair<flatbuffers::uoffset_t, const fb::MaterialEntry*>> listed;  // (index, entry)
    for (flatbuffers::uoffset_t i = 0; i < entries.size(); ++i) {
      const fb::MaterialEntry* e = entries.Get(i);
      const std::string label = entry_label(i, e);
      if (e->name() == nullptr) return fail(label + ": entry without a name");
      if (i > 0 && !(entries.Get(i - 1)->name()->str() < e->name()->str())) return fail(label + ": directory not sorted by unique name");
      if (!section_in_area(e->section_offset(), e->section_size(), lib->sections_size()))
        return fail(label + ": section out of the file's bounds or misaligned");
      if (e->raw_size() > kMaxSectionBytes) return fail(label + ": section size out of range");
      if (e->measured_table() < -1 || (e->measured_table() >= 0 && std::uint32_t(e->measured_table()) >= (lib->tables() ? lib->tables()->size() : 0)))
        return fail(label + ": names a measured table the file does not hold");
      if (!wanted.empty()) {
        const auto it = std::lower_bound(wanted.begin(), wanted.end(), e->name()->str());
        if (it == wanted.end() || *it != e->name()->str()) continue;  // not needed: left as stored
        wanted_found[std::size_t(it - wanted.begin())] = true;
      }
      listed.emplace_back(i, e);
    }
    for (std::size_t k = 0; k < wanted.size(); ++k)  // the first name asked for that the directory lacks
      if (!wanted_found[k]) return fail("no material '" + wanted[k] + "'");
    problem = index_tables(*lib, data + area_start, &impl->tables);
    if (!problem.empty()) return fail(problem);
    impl->lazy = options.lazy;
    impl->slice_choice = options.slice_choice;
    impl->sampler = options.sampler;
    impl->count = listed.size();
    impl->slots = std::make_unique<Slot[]>(listed.size());
    impl->materials.assign(listed.size(), Material(nullptr));
    for (std::size_t k = 0; k < listed.size(); ++k) {
      Slot& slot = impl->slots[k];
      slot.entry = listed[k].second;
      slot.stored = data + area_start + slot.entry->section_offset();
      slot.label = entry_label(listed[k].first, listed[k].second);
      if (slot.entry->measured_table() >= 0) slot.table = &impl->tables[std::size_t(slot.entry->measured_table())];
      if (options.lazy) continue;
      std::call_once(slot.once, [&] { slot.error = load_slot(&slot, impl->file, options.slice_choice, options.sampler); });
      if (!slot.error.empty()) return fail(slot.label + ": " + slot.error);
      impl->materials[k] = Material(slot.state.get());
    }
    impl_ = std::move(impl);
    if (!options.lazy) release_free_heap();
    return true;
  } catch (const std::bad_alloc&) {
    *error = path + ": out of memory while opening";
  } catch (...) {
    *error = path + ": unexpected failure while opening";
  }
  return false;
}

namespace {

// *error = the pieces joined, or empty where memory runs out (the callers are noexcept).
void set_error(std::string* error, std::initializer_list<std::string_view> pieces) noexcept {
  try {
    error->clear();
    for (std::string_view p : pieces) error->append(p);
  } catch (...) {
    error->clear();
  }
}

}  // namespace

// Slot i's material, loaded first if the library is lazy; nullptr (with *error) if it fails to.
const Material* Library::loaded(std::size_t i, std::string* error) const noexcept {
  Slot& slot = impl_->slots[i];
  if (impl_->lazy) {
    try {
      std::call_once(slot.once, [&] {
        slot.error = load_slot(&slot, impl_->file, impl_->slice_choice, impl_->sampler);
        if (slot.error.empty()) impl_->materials[i] = Material(slot.state.get());
        if (slot.entry->raw_size() >= kTrimAfterBytes) release_free_heap();
      });
    } catch (const std::bad_alloc&) {
      slot.error = "out of memory while loading";  // call_once lets a throw try again next time
    } catch (...) {
      slot.error = "unexpected failure while loading";
    }
  }
  if (slot.state == nullptr) {
    if (error != nullptr) set_error(error, {impl_->path, ": ", slot.label, ": ", slot.error});
    return nullptr;
  }
  return &impl_->materials[i];
}

const Material* Library::find(std::string_view name, std::string* error) const noexcept {
  if (!impl_) return nullptr;
  const Slot* slots = impl_->slots.get();
  const Slot* end = slots + impl_->count;
  const Slot* it = std::lower_bound(slots, end, name, [](const Slot& s, std::string_view n) {
    return std::string_view(s.entry->name()->c_str(), s.entry->name()->size()) < n;
  });
  if (it == end || std::string_view(it->entry->name()->c_str(), it->entry->name()->size()) != name) {
    if (error != nullptr) set_error(error, {impl_->path, ": no material '", name, "'"});
    return nullptr;
  }
  return loaded(std::size_t(it - slots), error);
}

std::size_t Library::size() const noexcept { return impl_ ? impl_->count : 0; }
const Material& Library::material(std::size_t i) const noexcept {
  loaded(i, nullptr);
  return impl_->materials[i];
}
std::size_t Library::file_size() const noexcept { return impl_ ? impl_->file.size() : 0; }
std::size_t Library::stored_section_size(std::size_t i) const noexcept { return std::size_t(impl_->slots[i].entry->section_size()); }
bool Library::lazy() const noexcept { return impl_ && impl_->lazy; }

}  // namespace brdfbake
