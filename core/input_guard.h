// The edge between a parser and the user: a std::logic_error raised while an input is read
// (std::out_of_range from a library's .at() on a length the file gave, std::length_error
// from a size it gave) means the file is malformed, so it becomes an InputError naming the
// file (exit 2, "blanch: error: FILE: ...") instead of the library's own message (exit 1).
#pragma once
#include <stdexcept>
#include <string>
#include <utility>

#include "core/error.h"

namespace blanch {

/// Runs `read()`, the reading of the input `file`, and returns what it returns; a
/// std::logic_error it raises is rethrown as an InputError naming `file`.
template <typename Read>
auto reading_input(const std::string& file, Read&& read) -> decltype(read()) {
    try {
        return std::forward<Read>(read)();
    } catch (const std::out_of_range&) {
        throw InputError(file, "malformed file: an index, offset or length in it is out of range");
    } catch (const std::length_error&) {
        throw InputError(file, "malformed file: a size in it is too large");
    } catch (const std::logic_error& e) {
        throw InputError(file, std::string("malformed file: ") + e.what());
    }
}

}  // namespace blanch
