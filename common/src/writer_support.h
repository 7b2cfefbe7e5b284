#pragma once
// Field names in formats whose headers split on blanks (PLY, PCD, text). Private to volchange_common.

#include <string>

namespace volchange {

/// \p name with every blank or control character (and \p also, if given) replaced by '_', so that a header
/// splits back into the same names; "field" when empty.
std::string singleWordName(const std::string& name, char also = '\0');

}  // namespace volchange
