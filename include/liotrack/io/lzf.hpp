#pragma once
// LZF decompression (the format of liblzf by Marc Lehmann, used by PCD binary_compressed).
//
// A stream is a sequence of runs, each starting with a control byte c:
//   c < 32              a literal run: the next c + 1 bytes are copied to the output;
//   c >= 32             a back-reference: len = c >> 5 (7 means 7 + the next byte), then
//                       offset = ((c & 31) << 8) + next byte + 1; copy len + 2 bytes starting
//                       `offset` bytes back in the output (the ranges may overlap, which
//                       repeats a pattern).

#include <cstddef>
#include <string>
#include <string_view>

namespace liotrack {

/// Decompresses `in` into exactly `out_size` bytes. std::invalid_argument when the stream is
/// corrupt: a run past the end of the input, a reference before the start of the output, or an
/// output size other than `out_size`.
std::string lzf_decompress(std::string_view in, std::size_t out_size);

}  // namespace liotrack
