// A measured table's section (schema/baked_library.fbs, MeasuredTable): checked, inflated where
// compressed, and its values checked, once per file however many materials sample it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/models.h"
#include "mapped_file.h"

namespace brdfbake::detail {

// Loads the table `entry` describes, whose stored bytes start at `stored` in `file` (within it:
// checked at open). A raw table is read in place; a compressed one is restored from its planes
// into *inflated as it inflates, and its pages in the file are let go. Returns "" with *out
// pointing at the values, or the problem.
std::string load_measured_table(const fb::MeasuredTable& entry, const std::uint8_t* stored, const MappedFile& file,
                                std::unique_ptr<std::uint64_t[]>* inflated, models::Merl* out);

}  // namespace brdfbake::detail
