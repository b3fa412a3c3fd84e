#include "cache/bake_key.h"

#define XXH_INLINE_ALL
#include <xxhash.h>

#include "brdfbake/runtime.h"
#include "cache/bake_source_hash.h"

namespace brdfbake::compiler {
namespace {

// A streaming XXH3-128 whose every field is framed by its size, so that no two different
// sequences of fields hash the same bytes.
class KeyHasher {
 public:
  KeyHasher() { XXH3_128bits_reset(&state_); }

  void bytes(const void* data, std::size_t n) {
    const std::uint64_t size = n;
    XXH3_128bits_update(&state_, &size, sizeof size);
    XXH3_128bits_update(&state_, data, n);
  }
  void text(const std::string& s) { bytes(s.data(), s.size()); }
  template <class T>
  void value(const T& v) { bytes(&v, sizeof v); }
  BakeKey digest() const {
    const XXH128_hash_t h = XXH3_128bits_digest(&state_);
    return {h.low64, h.high64};
  }

 private:
  XXH3_state_t state_;
};

}  // namespace

const std::string& generator_id() {
  static const std::string id = std::string("brdfbake ") + BRDFBAKE_VERSION + " (bake source " +
                                std::string(BRDFBAKE_BAKE_SOURCE_HASH).substr(0, 16) + ")";
  return id;
}

BakeKey bake_key(const MaterialSpec& spec) {
  KeyHasher h;
  h.text(generator_id());
  h.value(kFormatVersion);
  h.text(spec.name);
  h.value(static_cast<std::uint8_t>(spec.model));
  h.value(spec.parameters.size());
  for (const ParameterValue& p : spec.parameters) {
    h.text(p.name);
    h.bytes(p.values.data(), p.values.size() * sizeof(double));
    h.text(p.text);
    h.value(p.defaulted);
  }
  h.bytes(spec.coefficients.data(), spec.coefficients.size() * sizeof(double));
  h.value(spec.settings.theta_slices);
  h.value(spec.settings.phi_slices);
  h.value(spec.settings.max_depth);
  h.value(spec.settings.n_max);
  h.value(spec.settings.merge_budget);
  h.value(static_cast<std::uint8_t>(spec.disk_map));
  h.value(spec.azimuths.count);
  h.value(spec.azimuths.symmetry.period);
  h.value(spec.azimuths.symmetry.mirror);
  h.value(spec.azimuths.symmetry.origin);
  h.value(spec.measured_digest);
  h.value(spec.measured_half);  // a table exact in half precision has the same digest either way
  return h.digest();
}

}  // namespace brdfbake::compiler
