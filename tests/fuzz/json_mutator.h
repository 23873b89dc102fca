#pragma once
/// @file
/// A structure-aware mutator for project_fuzz (issue 11): the plain byte fuzzer spends most runs
/// on inputs that are no longer JSON, so the project's validation behind the parser is reached
/// rarely. mutateJson parses the input and changes one value of the document (a number to a
/// boundary or a scaled value, a string to another word of the format, a member removed, an array
/// element duplicated or dropped, a value turned into another type, a subtree copied over another)
/// and writes it back compact. Not JSON, or too long afterwards: 0, and the caller falls back to
/// libFuzzer's byte mutation.

#include <cstddef>
#include <cstdint>

namespace waterbed::fuzz {

/// Mutates the JSON document in data[0, size) in place (capacity maxSize), deterministic in
/// `seed`. Returns the new size, or 0 if the input is not a JSON object or array or the result
/// does not fit.
std::size_t mutateJson(std::uint8_t* data, std::size_t size, std::size_t maxSize,
                       unsigned int seed);

}  // namespace waterbed::fuzz
