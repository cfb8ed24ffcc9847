#pragma once
// Natural ("human") order of file names: runs of digits compare as numbers, so frame2.png comes
// before frame10.png. Equal numbers with different zero padding ("01" vs "1") and otherwise equal
// names fall back to plain byte order, so the order is total and deterministic.

#include <string_view>

namespace sigtrack::sources::details {

bool natural_less(std::string_view a, std::string_view b);

}  // namespace sigtrack::sources::details
